"""Where a run's samples go while it runs: the variable table, and the sinks that take the
finished rows of the kernel's bounded buffers.

The kernel writes into buffers of fixed size and returns to the driver before they fill; the
driver hands the rows no later step can change to a sink. ``MemorySink`` keeps them (the
dataset is an ordinary in-memory ``xarray.Dataset``); ``FileSink`` appends them to a NetCDF-4
file as the run goes, so memory stays bounded whatever the end time, and the dataset is then
read back lazily (only what is asked for is read). Both give the same variables, attributes and numbers.
"""

from __future__ import annotations

import functools
import hashlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from .._version import __version__
from ..config import Config, has_amb, has_spin_torque, has_supports, has_thermal, stations
from ..models.common import layout as L
from ..solver import layout as S

# Rows per buffer and per file chunk: 2^16 samples (6.5 s at 10 kHz), a few tens of MB.
CHUNK_ROWS = 1 << 16
LOG_ROWS = 4096
COMPRESSION = {"compression": "gzip", "compression_opts": 1, "shuffle": True}
TIME_ATTRS = {"units": "s", "long_name": "time since the drop"}
STATION_ATTRS = {"long_name": "auxiliary-bearing station"}


@dataclass(frozen=True)
class Column:
    """One time-series variable of the run: where its values come from in the kernel's rows.

    A station variable (``station`` True) has one index per station and the dimensions
    (time, station); any other has one index and the dimension time."""

    name: str
    source: str  # "state", "obs", "mode", "peak", or "ab_x"/"ab_y" (model B's AB points)
    index: tuple[int, ...]
    dtype: str
    attrs: dict[str, Any]
    station: bool = False

    @property
    def dims(self) -> tuple[str, ...]:
        return ("time", "station") if self.station else ("time",)


# CF flag attributes of the discrete variables (CF 1.10 §3.5).
def _flags(name: str) -> dict[str, Any]:
    if name.startswith("valid"):
        return {"flag_values": np.array([0, 1], dtype="i1"),
                "flag_meanings": "outside_model_range within_model_range"}
    if name.endswith("contact"):
        return {"flag_values": np.array([0, 1], dtype="i1"), "flag_meanings": "off on"}
    if name.startswith("ring_mode"):
        return {"flag_values": np.array([-1, 0, 1], dtype="i1"),
                "flag_meanings": "turning_negative stuck turning_positive"}
    return {"flag_values": np.array([-1, 0, 1], dtype="i1"),
            "flag_meanings": "slip_negative stick slip_positive"}


# Observables that are flags: stored as int8 with their flag attributes.
FLAG_OBS = frozenset({"valid"})
STATION_VARIABLES = frozenset((*L.STATION_STATES, *L.STATION_POINT, *L.STATION_OBS,
                               *L.STATION_MODES, *L.STATION_PEAKS))
# The kernels' slots of the stations after the first (read through their first station's name).
_LATER_SLOTS = frozenset(L.station_slot(name, k) for name in STATION_VARIABLES
                         for k in range(1, L.MAX_STATIONS))


def _station_long_name(long: str) -> str:
    for lead in ("upper AB ", "upper AB: ", "upper "):
        if long.startswith(lead):
            return long[len(lead):]
    return long


def station_names(cfg: Config) -> list[str]:
    """The names of the case's stations: the run file's ``station`` coordinate."""
    return [st.name for st in stations(cfg)]


def columns(cfg: Config) -> list[Column]:
    """The run's time-series variables, in file order, with CF ``units`` and ``long_name``."""
    amb = getattr(cfg.machine, "amb", None)
    pid = amb is not None and any(p.integral_gain_N_per_m_s > 0.0 for p in amb.planes)
    n_modes = cfg.machine.rotor.n_modes if cfg.model == "flexible" else 0
    return list(_columns(cfg.model, len(stations(cfg)), has_supports(cfg), has_spin_torque(cfg),
                         has_amb(cfg), pid, has_thermal(cfg), n_modes))


_RIGID_LATERAL = frozenset(("x0", "y0", "tilt_x", "tilt_y", "vx0", "vy0", "tilt_rate_x",
                            "tilt_rate_y"))


def _flex_fields(n_modes: int) -> tuple:
    """Model flexible's reduced coordinates (its packer's ``modal_fields``, by the count)."""
    from types import SimpleNamespace

    from ..models.flexible.pack import modal_fields

    return modal_fields(SimpleNamespace(machine=SimpleNamespace(
        rotor=SimpleNamespace(n_modes=n_modes))))


@functools.cache
def _columns(model: str, n_st: int, supported: bool = False, spin_torque: bool = False,
             amb: bool = False, pid: bool = False, thermal: bool = False,
             n_modes: int = 0) -> tuple[Column, ...]:
    # Built once per model and number of stations (a run asks for it several times; building
    # it was a tenth of a 50 ms run's time). Its attribute dicts are shared: read, not changed.
    from ..models.rigid_5dof import layout as LB

    model_b = model in ("rigid_5dof", "flexible")
    flexible = model == "flexible"
    out: list[Column] = []

    def add(fields, source):
        where = {name: j for j, (name, _, _) in enumerate(fields)}
        for j, (name, unit, long) in enumerate(fields):
            if name in _LATER_SLOTS or name.startswith("margin_") or name in L.INTERNAL_OBS:
                continue
            if flexible and source == "state" and name in _RIGID_LATERAL:
                continue  # model flexible's lateral motion is its reduced coordinates
            if (name in L.SUPPORT_VARIABLES and not supported) or (
                    name in L.SPIN_TORQUE_VARIABLES and not spin_torque) or (
                    name in L.AMB_VARIABLES and not amb) or (
                    name in L.AMB_PID_VARIABLES and not pid) or (
                    name in L.THERMAL_VARIABLES and not thermal):
                continue  # a case without the feature writes the files it always did
            dtype = "i1" if source == "mode" or name in FLAG_OBS else "f8"
            attrs: dict[str, Any] = {"units": unit, "long_name": long}
            if dtype == "i1":
                attrs.update(_flags(name))
            if name in STATION_VARIABLES:
                attrs["long_name"] = _station_long_name(long)
                index = tuple(where[L.station_slot(name, k)] for k in range(n_st))
                out.append(Column(name, source, index, dtype, attrs, station=True))
            else:
                out.append(Column(name, source, (j,), dtype, attrs))
        if source == "state" and model_b and not flexible:
            # The AB points, so that every metric and figure reads model B as it reads model A.
            for axis in L.STATION_POINT:
                out.append(Column(axis, f"ab_{axis}", tuple(range(n_st)), "f8",
                                  {"units": "m", "long_name": f"AB-plane rotor position, {axis}"},
                                  station=True))

    add((LB.STATE_FIELDS_B if model_b else L.STATE_FIELDS)
        + (L.thermal_state_fields(LB.N_ST if model_b else 1) if thermal else ())
        + (_flex_fields(n_modes) if flexible else ()), "state")
    add(L.OBS_FIELDS, "obs")
    add(LB.MODE_FIELDS_B if model_b else L.MODE_FIELDS, "mode")
    add(L.PEAK_FIELDS, "peak")
    return tuple(out)


def values_per_sample(cfg: Config) -> int:
    """The values a run writes per output sample (a station variable one per station): what
    its output plan, its memory bound and its disk check count."""
    return sum(len(c.index) for c in columns(cfg))


def chunk_values(cfg: Config, cols: list[Column], ys: np.ndarray, obs: np.ndarray,
                 modes: np.ndarray, peaks: np.ndarray) -> dict[str, np.ndarray]:
    """Each variable's values over a block of kernel rows (contiguous copies; a station
    variable as rows × stations)."""
    from ..models.rigid_5dof import layout as LB
    from ..models.rigid_5dof.rhs import ab_offset

    src = {"state": ys, "obs": obs, "mode": modes, "peak": peaks}
    out: dict[str, np.ndarray] = {}
    ab: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    for c in cols:
        if c.source in src:
            block = src[c.source]
            if c.station:
                # Column by column (numpy's fancy indexing of a list of columns was a twentieth
                # of a 20 s run's time).
                v = np.empty((block.shape[0], len(c.index)), dtype=c.dtype)
                for k, i in enumerate(c.index):
                    v[:, k] = block[:, i]
                out[c.name] = v
            else:
                out[c.name] = np.ascontiguousarray(block[:, c.index[0]], dtype=c.dtype)
            continue
        for k in c.index:
            if k not in ab:
                h = stations(cfg)[k].height_m
                ab[k] = ab_offset(ys[:, LB.B_X0], ys[:, LB.B_Y0], ys[:, LB.B_PX],
                                  ys[:, LB.B_PY], h)
        axis = 0 if c.source == "ab_x" else 1
        out[c.name] = np.ascontiguousarray(np.stack([ab[k][axis] for k in c.index], axis=1))
    return out


def log_values(rows: np.ndarray) -> dict[str, np.ndarray]:
    """The contact log's variables from rows of the kernel's log."""
    out = {}
    for j, (name, _, _) in enumerate(L.LOG_FIELDS):
        out[name] = np.ascontiguousarray(rows[:, j], dtype="i1" if j == S.LG_CH else "f8")
    return out


def log_attrs(j: int, unit: str, long: str) -> dict[str, Any]:
    attrs: dict[str, Any] = {"units": unit, "long_name": long}
    if j == S.LG_CH:
        attrs.update({"flag_values": np.arange(L.N_CHANNEL, dtype="i1"),
                      "flag_meanings": " ".join(L.CONTACT_CHANNELS)})
    return attrs


def dataset_attrs(cfg: Config) -> dict[str, str]:
    return {
        "Conventions": "CF-1.10",
        "title": f"rotordrop touchdown: {cfg.case_name}",
        "source": f"rotordrop {__version__}",
        "parameter_set": cfg.parameter_set,
        "model": cfg.model,
    }


class Digests:
    """SHA-256 of every variable's bytes, fed block by block in time order, and the digest of
    the whole data made of them: a changed sample anywhere changes it."""

    def __init__(self) -> None:
        self._h: dict[str, Any] = {}
        self._meta: dict[str, tuple[str, int]] = {}

    def update(self, name: str, values: np.ndarray) -> None:
        a = np.ascontiguousarray(values)
        if a.dtype.kind in "OUS":
            # Text (the station names): its characters, whichever way numpy holds them (an
            # in-memory array of fixed width, the objects a file's strings are read as, bytes).
            text = "\0".join(v.decode() if isinstance(v, bytes) else str(v) for v in a.ravel())
            a = np.frombuffer(text.encode(), dtype="u1").copy()
        if name not in self._h:
            self._h[name] = hashlib.sha256()
            self._meta[name] = (a.dtype.str, 0, a.shape[1:])
        self._h[name].update(a.tobytes())
        dtype, n, rest = self._meta[name]
        self._meta[name] = (dtype, n + a.shape[0], rest)

    def hexdigest(self) -> str:
        h = hashlib.sha256()
        for name in sorted(self._h):
            dtype, n, rest = self._meta[name]
            shape = str((n, *rest)).replace(" ", "") if rest else f"({n},)"  # 1-D as before
            h.update(f"{name}|{dtype}|{shape}|{self._h[name].hexdigest()}\n".encode())
        return h.hexdigest()


class MemorySink:
    """Keeps the rows in memory; ``finish`` gives an in-memory Dataset."""

    def __init__(self, cfg: Config, dt_out: float) -> None:
        self.cfg = cfg
        self.cols = columns(cfg)
        self.names = station_names(cfg)
        self.dt_out = dt_out
        self.n = 0
        self._parts: dict[str, list[np.ndarray]] = {c.name: [] for c in self.cols}
        self._log: dict[str, list[np.ndarray]] = {name: [] for name, _, _ in L.LOG_FIELDS}

    def append(self, values: dict[str, np.ndarray]) -> None:
        for name, v in values.items():
            self._parts[name].append(v)
        self.n += next(iter(values.values())).shape[0]

    def append_log(self, values: dict[str, np.ndarray]) -> None:
        for name, v in values.items():
            self._log[name].append(v)

    def read(self, name: str, i0: int, i1: int) -> np.ndarray:
        out, k = [], 0
        for part in self._parts[name]:
            a, b = max(i0 - k, 0), min(i1 - k, part.shape[0])
            if a < b:
                out.append(part[a:b])
            k += part.shape[0]
        return np.concatenate(out) if out else np.zeros(0)

    def finish(self) -> xr.Dataset:
        n_st = len(self.names)

        def joined(parts, dtype, station=False):
            if len(parts) == 1:
                return parts[0]
            if parts:
                return np.concatenate(parts)
            return np.zeros((0, n_st) if station else 0, dtype=dtype)

        data: dict[str, Any] = {
            c.name: (c.dims, joined(self._parts.pop(c.name), c.dtype, c.station), dict(c.attrs))
            for c in self.cols}
        if self.cfg.output.contact_log:
            for j, (name, unit, long) in enumerate(L.LOG_FIELDS):
                data[name] = ("contact", joined(self._log[name], "i1" if j == S.LG_CH else "f8"),
                              log_attrs(j, unit, long))
        t = np.arange(self.n) * self.dt_out
        return xr.Dataset(data, coords={"time": ("time", t, TIME_ATTRS),
                                        "station": ("station", np.array(self.names),
                                                    STATION_ATTRS)},
                          attrs=dataset_attrs(self.cfg))


class FileSink:
    """Appends the rows to a NetCDF-4 file (h5netcdf, gzip level 1, chunks of ``CHUNK_ROWS``),
    digesting them on the way; ``finish`` closes it and returns its path.

    The time dimension is created with the planned number of samples and cut to the samples
    written at the end (HDF5 resizes chunked datasets within their maximum shape): an unlimited
    dimension would make every read ask all variables for their length."""

    def __init__(self, cfg: Config, dt_out: float, path: Path, n_planned: int,
                 compress: bool = True) -> None:
        import h5netcdf

        self.cfg = cfg
        self.cols = columns(cfg)
        self.names = station_names(cfg)
        self.dt_out = dt_out
        self.path = Path(path)
        self.n = 0
        self.n_log = 0
        self.digests = Digests()
        self._f = h5netcdf.File(self.path, "w")
        try:
            self._create(cfg, n_planned, compress)
        except BaseException:
            self._f.close()
            raise

    def _create(self, cfg: Config, n_planned: int, compress: bool) -> None:
        f = self._f
        f.dimensions["time"] = int(n_planned)
        rows = min(CHUNK_ROWS, int(n_planned))
        # A run file is compressed as save_result compresses; a temporary one is not (gzip
        # would cost more than the run).
        comp = COMPRESSION if compress else {}
        v = f.create_variable("time", ("time",), "f8", chunks=(rows,), **comp)
        v.attrs.update(TIME_ATTRS)
        import h5py

        n_st = len(self.names)
        f.dimensions["station"] = n_st
        v = f.create_variable("station", ("station",), dtype=h5py.string_dtype())
        v[:] = np.array(self.names, dtype=object)
        v.attrs.update(STATION_ATTRS)
        self.digests.update("station", np.array(self.names))
        for c in self.cols:
            f.create_variable(c.name, c.dims, c.dtype,
                              chunks=(rows, n_st) if c.station else (rows,),
                              **comp).attrs.update(c.attrs)
        if cfg.output.contact_log:
            f.dimensions["contact"] = None
            for j, (name, unit, long) in enumerate(L.LOG_FIELDS):
                f.create_variable(name, ("contact",), "i1" if j == S.LG_CH else "f8",
                                  chunks=(LOG_ROWS,), **COMPRESSION).attrs.update(
                                      log_attrs(j, unit, long))
        f.attrs.update(dataset_attrs(cfg))

    def append(self, values: dict[str, np.ndarray]) -> None:
        m = next(iter(values.values())).shape[0]
        n0, n1 = self.n, self.n + m
        t = np.arange(n0, n1) * self.dt_out
        self._f.variables["time"][n0:n1] = t
        self.digests.update("time", t)
        for name, v in values.items():
            self._f.variables[name][n0:n1] = v
            self.digests.update(name, v)
        self.n = n1

    def append_log(self, values: dict[str, np.ndarray]) -> None:
        if not self.cfg.output.contact_log:
            return
        m = next(iter(values.values())).shape[0]
        n0, n1 = self.n_log, self.n_log + m
        self._f.resize_dimension("contact", n1)
        for name, v in values.items():
            self._f.variables[name][n0:n1] = v
            self.digests.update(name, v)
        self.n_log = n1

    def read(self, name: str, i0: int, i1: int) -> np.ndarray:
        return np.asarray(self._f.variables[name][i0:i1])

    def finish(self) -> Path:
        if self.cfg.output.contact_log and self.n_log == 0:
            for name, _, _ in L.LOG_FIELDS:
                self.digests.update(name, np.zeros(0, dtype=self._f.variables[name].dtype))
        n_planned = self._f.dimensions["time"].size
        self._f.close()
        if self.n < n_planned:
            import h5py

            with h5py.File(self.path, "a") as h:
                h["time"].resize((self.n,))
                for c in self.cols:
                    h[c.name].resize((self.n, len(self.names)) if c.station else (self.n,))
        return self.path

    def abort(self) -> None:
        """Close (if still open) and remove the file."""
        try:
            self._f.close()  # a no-op if finish closed it
        except Exception:  # closing a half-written file may fail; it is removed anyway
            pass
        finally:
            self.path.unlink(missing_ok=True)


def open_lazily(path: Path) -> xr.Dataset:
    """A run's file as a lazily indexed Dataset: nothing is read until a value is asked for,
    and then only the samples asked for (``.chunk()`` makes it dask-backed where wanted)."""
    return xr.open_dataset(path, engine="h5netcdf")


# Rows per block when a run's variables are read back for analysis: 2^18 samples (26 s at
# 10 kHz), so a run of any length is analysed in bounded memory, and a run up to that long
# in one block (the same arithmetic as on whole arrays).
BLOCK_ROWS = 1 << 18


def n_samples(ds: xr.Dataset) -> int:
    return int(ds.sizes.get("time", 0))


def n_stations(ds: xr.Dataset) -> int:
    """The stations of a run's dataset (its ``station`` dimension)."""
    return int(ds.sizes.get("station", 1))


def read(ds: xr.Dataset, name: str, i0: int = 0, i1: int | None = None,
         station: int | None = 0) -> np.ndarray:
    """The samples i0 … i1 − 1 of one variable, as numpy (only those are read from a file); of
    a station variable, those of station ``station`` (an index: 0 is the first station; None:
    every station's, a column each)."""
    n = n_samples(ds)
    i1 = n if i1 is None else min(i1, n)
    i0 = max(min(i0, i1), 0)
    if name == "time" and "time" in ds.indexes:  # held in memory by xarray anyway
        return np.asarray(ds.indexes["time"][i0:i1])
    var = ds.variables[name]
    # A variable held in memory (a run without a file) is sliced as numpy: xarray's indexing
    # of a Variable costs tens of µs a call, most of a short run's analysis. A file's variable
    # is read through xarray, only the samples asked for.
    data = getattr(var, "_data", None)
    arr = data if isinstance(data, np.ndarray) and data.ndim == len(var.dims) else var
    if "station" in var.dims and station is not None:
        return np.asarray(arr[i0:i1, station] if arr is data else var[i0:i1, station].values)
    if station and name in STATION_VARIABLES:
        # A dataset from before the station dimension (with_station_dimension reads those):
        # reading its first station's values for another would be silently wrong.
        raise ValueError(f"{name!r} has no station dimension: station {station} cannot be read "
                         "(a run file's dataset from before it: load it with load_result)")
    return np.asarray(arr[i0:i1] if arr is data else var[i0:i1].values)


def blocks(ds: xr.Dataset, names, *, i0: int = 0, i1: int | None = None,
           rows: int | None = None, station: int | None = 0):
    """Blocks of samples in time order: ``(a, b, values)``, ``values[name]`` the samples
    a … b − 1 of each variable named (``BLOCK_ROWS`` at a time unless ``rows``; a station
    variable's of station ``station``)."""
    n = n_samples(ds)
    i1 = n if i1 is None else min(i1, n)
    rows = BLOCK_ROWS if rows is None else rows
    for a in range(max(i0, 0), i1, rows):
        b = min(a + rows, i1)
        yield a, b, {name: read(ds, name, a, b, station) for name in names}


def column_max(ds: xr.Dataset, name: str, i0: int = 0, i1: int | None = None,
               initial: float = 0.0, station: int = 0) -> float:
    """max over samples i0 … i1 − 1 of one variable (of one station), block by block."""
    m = initial
    for _, _, v in blocks(ds, [name], i0=i0, i1=i1, station=station):
        m = float(np.max([m, v[name].max(initial=initial)]))  # a NaN sample stays NaN
    return m



def _lazy(var: xr.Variable) -> xr.Variable:
    """The variable as a dask array in blocks (read when asked for), or read whole where dask
    is not installed: a file from before the station dimension then loads its station
    variables into memory (runs of that time were written whole in memory too)."""
    try:
        return var.chunk({"time": BLOCK_ROWS})
    except ImportError:
        return var.load()


def with_station_dimension(ds: xr.Dataset, cfg: Config) -> xr.Dataset:
    """A run's dataset in today's layout: a run file written before the ``station`` dimension
    (the first station's variables under their names, model B's lower AB's as ``*_lower``
    copies) gets each station variable as (time, station), lazily (dask), as ``simulate`` makes
    it. A dataset that has the dimension is returned as it is."""
    if "station" in ds.dims:
        return ds
    names = station_names(cfg)
    new: dict[str, xr.DataArray] = {}
    gone: list[str] = []
    for base in sorted(STATION_VARIABLES):
        slots = [L.station_slot(base, k) for k in range(len(names))]
        present = [slot in ds.variables for slot in slots]
        if not any(present):
            continue
        if not all(present):
            raise ValueError(f"not a valid rotordrop run file: {base!r} lacks "
                             f"{[s for s, p in zip(slots, present, strict=True) if not p]} for "
                             f"its stations {names}")
        parts = [_lazy(ds[slot].variable) for slot in slots]
        var = xr.Variable.concat(parts, dim="station").transpose("time", "station")
        attrs = dict(ds[base].attrs)
        attrs["long_name"] = _station_long_name(str(attrs.get("long_name", base)))
        new[base] = xr.DataArray(var, dims=("time", "station"), attrs=attrs)
        gone += slots[1:]
    out = ds.drop_vars(gone).assign(new)
    return out.assign_coords(station=("station", np.array(names), STATION_ATTRS))
