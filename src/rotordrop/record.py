"""Touchdown records: the measured channels of a drop (a machine's displacement sensors and its
tachometer), read from CSV, Parquet or NetCDF, or made from a rotordrop run (a synthetic record
with sensor noise and quantisation, for testing what is estimated from records).

A record holds, per sensor plane at an auxiliary-bearing station, the journal's x and y, and
the spin speed; times in s, positions in m, speeds in rad/s once read (a record's own units
are converted once, at reading, as every input is).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

# Columns of the files rotordrop writes (and reads without a [record] section).
DEFAULT_COLUMNS = {"time": "time_s", "spin_speed": "spin_speed_rad_s"}


def _plane_columns(station: str) -> tuple[str, str]:
    return f"x_{station}_m", f"y_{station}_m"


class RecordPlane(BaseModel):
    """A sensor plane: at an auxiliary-bearing station (``station``), or anywhere along the
    rotor (``height_m`` above its centre of mass, and a ``name``): its x and y columns and their
    unit. A plane away from the stations is mapped to them as the rigid rotor's line
    (``station_planes``)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    station: str | None = Field(default=None, description="the station whose bearing plane the "
                                "sensors measure")
    name: str | None = Field(default=None, description="a plane away from the stations: its name")
    height_m: float | None = Field(default=None, description="the plane's signed height above "
                                   "the centre of mass (a station's own where it is one)")
    x: str = Field(description="column of the journal's x")
    y: str = Field(description="column of the journal's y")
    unit: str = Field(default="m", description="unit of x and y, e.g. 'm', 'mm', 'um'")

    @model_validator(mode="after")
    def _named(self) -> RecordPlane:
        if self.station is None and (self.name is None or self.height_m is None):
            raise ValueError("a sensor plane is a station's (station = …) or one away from them "
                             "(name = … and height_m = …)")
        if self.station is not None and self.name is not None:
            raise ValueError(f"name = {self.name!r}: a station's plane is named by its station")
        return self

    @property
    def label(self) -> str:
        return self.station if self.station is not None else self.name


class RecordRingSpeed(BaseModel):
    """A station's inner-ring speed channel (a tachometer on the auxiliary bearing's ring)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    station: str
    column: str
    unit: str = Field(default="rad/s", description="e.g. 'rad/s', 'rpm', 'Hz'")


class RecordHousingAcceleration(BaseModel):
    """A station's housing accelerometers: their x and y columns and their unit."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    station: str
    x: str
    y: str
    unit: str = Field(default="m/s^2", description="e.g. 'm/s^2', 'g0' (standard gravity; "
                      "'g' is the gram)")


class RecordSpec(BaseModel):
    """What a record file holds: the ``[record]`` section of a case or a record's sidecar."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    time: str | None = Field(default="time_s", description="column of the time; None: the "
                             "samples are equally spaced at rate_hz from t = 0")
    time_unit: str = Field(default="s")
    rate_hz: float | None = Field(default=None, gt=0.0, description="the sampling rate of a "
                                  "file without a time column")
    axial: str | None = Field(default=None, description="column of the rotor's axial position "
                              "z (up +), if measured")
    axial_unit: str = Field(default="m")
    inner_ring_speeds: tuple[RecordRingSpeed, ...] = Field(
        default=(), description="the stations' inner-ring speed channels, if measured")
    housing_accelerations: tuple[RecordHousingAcceleration, ...] = Field(
        default=(), description="the stations' housing accelerometers, if fitted")
    spin_speed: str = Field(default="spin_speed_rad_s", description="column of the spin speed")
    spin_speed_unit: str = Field(default="rad/s", description="e.g. 'rad/s', 'rpm', 'Hz'")
    planes: tuple[RecordPlane, ...] = Field(default=(), description="the sensor planes; empty: "
                                            "x_<station>_m, y_<station>_m for every column pair")
    noise_m: float | None = Field(default=None, ge=0.0, description="the displacement sensors' "
                                  "noise (standard deviation), if known")

    @model_validator(mode="before")
    @classmethod
    def _rate_means_no_time(cls, data: Any) -> Any:
        # TOML has no null: a rate given without a time column is a file without one
        if isinstance(data, dict) and data.get("rate_hz") is not None and "time" not in data:
            return {**data, "time": None}
        return data

    @model_validator(mode="after")
    def _time_or_rate(self) -> RecordSpec:
        if self.time is None and self.rate_hz is None:
            raise ValueError("time: a record without a time column needs its rate_hz")
        if self.time is not None and self.rate_hz is not None:
            raise ValueError(f"rate_hz = {self.rate_hz}: give the time column or the rate, "
                             "not both")
        if self.time is None and "time_unit" in self.model_fields_set:
            raise ValueError("time_unit: there is no time column (the rate gives the time)")
        return self

    @model_validator(mode="after")
    def _planes_once(self) -> RecordSpec:
        labels = [p.label for p in self.planes]
        if dup := next((x for x in labels if labels.count(x) > 1), None):
            raise ValueError(f"planes: {dup!r} is given {labels.count(dup)} times (each plane "
                             "once, by its station or its name)")
        return self


@dataclass
class Record:
    """A touchdown record in SI: the time, each station's journal x, y, the spin speed."""

    time_s: np.ndarray
    spin_speed_rad_s: np.ndarray
    planes: dict[str, tuple[np.ndarray, np.ndarray]]  # station → (x_m, y_m)
    noise_m: float | None = None
    meta: dict[str, Any] = field(default_factory=dict)
    # The optional channels: the axial position, each station's inner-ring speed and housing
    # accelerations (what a machine may have besides its displacement sensors and tachometer).
    axial_m: np.ndarray | None = None
    ring_speed_rad_s: dict[str, np.ndarray] = field(default_factory=dict)
    housing_acceleration_m_s2: dict[str, tuple[np.ndarray, np.ndarray]] = field(
        default_factory=dict)

    def __post_init__(self) -> None:
        n = self.time_s.size
        if n < 3:
            raise ValueError(f"a record needs at least 3 samples, this one has {n}")
        if np.any(np.diff(self.time_s) <= 0.0):
            raise ValueError("the record's time must increase from sample to sample")
        arrays = [self.spin_speed_rad_s, *(a for xy in self.planes.values() for a in xy),
                  *([] if self.axial_m is None else [self.axial_m]),
                  *self.ring_speed_rad_s.values(),
                  *(a for xy in self.housing_acceleration_m_s2.values() for a in xy)]
        if any(a.shape != (n,) for a in arrays):
            raise ValueError("every channel needs one value per time sample")
        if not all(np.all(np.isfinite(a)) for a in (self.time_s, *arrays)):
            raise ValueError("the record has a value that is not finite (a gap must be cut out)")
        if not self.planes:
            raise ValueError("the record has no sensor plane (x, y of a station)")

    @property
    def rate_hz(self) -> float:
        return float((self.time_s.size - 1) / (self.time_s[-1] - self.time_s[0]))

    def frame(self):
        """The record as a pandas DataFrame with rotordrop's column names."""
        import pandas as pd

        cols: dict[str, np.ndarray] = {"time_s": self.time_s,
                                       "spin_speed_rad_s": self.spin_speed_rad_s}
        for st, (x, y) in self.planes.items():
            cx, cy = _plane_columns(st)
            cols[cx], cols[cy] = x, y
        if self.axial_m is not None:
            cols["z_m"] = self.axial_m
        for st, w in self.ring_speed_rad_s.items():
            cols[f"inner_ring_speed_{st}_rad_s"] = w
        for st, (ax, ay) in self.housing_acceleration_m_s2.items():
            cols[f"ax_housing_{st}_m_s2"], cols[f"ay_housing_{st}_m_s2"] = ax, ay
        return pd.DataFrame(cols)

    def sliced(self, a: int, b: int) -> Record:
        """Samples a … b − 1, every channel."""
        return Record(self.time_s[a:b], self.spin_speed_rad_s[a:b],
                      {p: (x[a:b], y[a:b]) for p, (x, y) in self.planes.items()},
                      self.noise_m, self.meta,
                      None if self.axial_m is None else self.axial_m[a:b],
                      {k: v[a:b] for k, v in self.ring_speed_rad_s.items()},
                      {k: (x[a:b], y[a:b]) for k, (x, y) in self.housing_acceleration_m_s2.items()})


def _convert(values: np.ndarray, unit: str, target: str, what: str) -> np.ndarray:
    from .units import registry

    ureg = registry()
    try:
        if target == "rad/s":
            from .units import _angular_rate_rad_s

            factor = _angular_rate_rad_s(ureg.Quantity(1.0, unit))
        else:
            factor = float(ureg.Quantity(1.0, unit).to(target).magnitude)
    except Exception as exc:  # pint's errors: a unit that is no unit, or of another dimension
        raise ValueError(f"record {what} unit {unit!r}: not a unit of {target} ({exc})") from None
    return np.asarray(values, dtype=float) * factor


def read_record_spec(case: str | Path) -> RecordSpec | None:
    """The ``[record]`` section of a case file (how its record's columns are named and in which
    units), or None where the file has none. A file that cannot be read raises
    :class:`rotordrop.ConfigError`, a bad section ``ValueError`` naming the field."""
    from .casefile import read_case_file, split_study_sections

    _, study = split_study_sections(read_case_file(Path(case)))
    return RecordSpec.model_validate(study["record"]) if "record" in study else None


def read_record(path: str | Path, spec: RecordSpec | None = None) -> Record:
    """A record from a CSV, Parquet or NetCDF file (by its suffix), its columns named by
    ``spec`` (rotordrop's own names without). A rotordrop run file is a record too: its ``x``,
    ``y`` at every station and its ``spin_speed``."""
    import pandas as pd

    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".nc":
        import xarray as xr

        with xr.open_dataset(path) as ds:
            if "station" in ds.dims and "x" in ds and "spin_speed" in ds:  # a run file
                planes = {str(st): (ds["x"].sel(station=st).values.astype(float),
                                    ds["y"].sel(station=st).values.astype(float))
                          for st in ds["station"].values}
                rings = ({str(st): ds["inner_ring_speed"].sel(station=st).values.astype(float)
                          for st in ds["station"].values} if "inner_ring_speed" in ds else {})
                return Record(ds["time"].values.astype(float),
                              ds["spin_speed"].values.astype(float), planes,
                              meta={"source": str(path), "kind": "rotordrop run file"},
                              axial_m=ds["z"].values.astype(float) if "z" in ds else None,
                              ring_speed_rad_s=rings)
            df = ds.to_dataframe().reset_index()
    elif suffix == ".csv":
        df = pd.read_csv(path)
    elif suffix in (".parquet", ".pq"):
        df = pd.read_parquet(path)
    else:
        raise ValueError(f"{path}: a record is a .csv, .parquet or .nc file")
    own_names = spec is None
    spec = spec or RecordSpec()
    cols = [str(c) for c in df.columns]
    planes_spec = spec.planes or tuple(
        RecordPlane(station=c[2:-2], x=c, y=f"y_{c[2:-2]}_m") for c in cols
        if c.startswith("x_") and c.endswith("_m") and f"y_{c[2:-2]}_m" in cols)
    rings, housings, axial = spec.inner_ring_speeds, spec.housing_accelerations, spec.axial
    if own_names:  # rotordrop's own names for the optional channels
        axial = "z_m" if "z_m" in cols else None
        rings = tuple(RecordRingSpeed(station=c[17:-6], column=c) for c in cols
                      if c.startswith("inner_ring_speed_") and c.endswith("_rad_s"))
        housings = tuple(RecordHousingAcceleration(station=c[11:-5], x=c,
                                                   y=f"ay_housing_{c[11:-5]}_m_s2")
                         for c in cols if c.startswith("ax_housing_") and c.endswith("_m_s2")
                         and f"ay_housing_{c[11:-5]}_m_s2" in cols)
    need = [*([spec.time] if spec.time is not None else []), spec.spin_speed,
            *(c for p in planes_spec for c in (p.x, p.y)), *([axial] if axial else []),
            *(r.column for r in rings), *(c for h in housings for c in (h.x, h.y))]
    if missing := [c for c in need if c not in cols]:
        raise ValueError(f"{path}: no column {', '.join(map(repr, missing))} (the columns are "
                         f"{', '.join(cols)})")
    if spec.time is not None:
        t = _convert(df[spec.time].to_numpy(), spec.time_unit, "s", "time")
    else:
        t = np.arange(len(df), dtype=float) / spec.rate_hz
    w = _convert(df[spec.spin_speed].to_numpy(), spec.spin_speed_unit, "rad/s", "spin speed")
    planes = {p.label: (_convert(df[p.x].to_numpy(), p.unit, "m", f"{p.label} x"),
                        _convert(df[p.y].to_numpy(), p.unit, "m", f"{p.label} y"))
              for p in planes_spec}
    heights = {p.label: p.height_m for p in planes_spec if p.height_m is not None}
    return Record(
        t, w, planes, spec.noise_m, {"source": str(path), "plane_heights": heights},
        _convert(df[axial].to_numpy(), spec.axial_unit, "m", "axial") if axial else None,
        {r.station: _convert(df[r.column].to_numpy(), r.unit, "rad/s",
                             f"{r.station} inner-ring speed") for r in rings},
        {h.station: (_convert(df[h.x].to_numpy(), h.unit, "m/s^2", f"{h.station} housing x"),
                     _convert(df[h.y].to_numpy(), h.unit, "m/s^2", f"{h.station} housing y"))
         for h in housings})


def pivots(cfg) -> bool:
    """True where the rigid rotor's line goes through its centre of mass (model A's rotor
    pivots there; model B's with its centre held)."""
    return cfg.model == "rigid_3dof" or bool(getattr(cfg.machine.rotor, "center_of_mass_fixed",
                                                     False))


def line_weights(z_from: np.ndarray, z_to: np.ndarray, pivot: bool) -> np.ndarray:
    """(len(z_to), len(z_from)): the weights that give a rigid rotor's lateral displacement at
    heights ``z_to`` from its displacements at ``z_from``, the line through them fitted by
    least squares (through the centre of mass, z = 0, when ``pivot`` is true)."""
    z_from, z_to = np.asarray(z_from, dtype=float), np.asarray(z_to, dtype=float)
    X = z_from[:, None] if pivot else np.column_stack([np.ones_like(z_from), z_from])
    if np.linalg.matrix_rank(X) < X.shape[1]:
        raise ValueError("the record's sensor planes cannot place the rotor's line (a free "
                         "rotor needs two planes at different heights)")
    rows = z_to[:, None] if pivot else np.column_stack([np.ones_like(z_to), z_to])
    return rows @ np.linalg.pinv(X)


def station_planes(record: Record, cfg) -> Record:
    """The record at the case's stations' planes: as it is where every plane is a station's;
    else the journal's line through the sensor planes (least squares, a straight line for the
    rigid rotor; through the held centre of mass for model A, whose rotor pivots there),
    evaluated at each station. The noise grows by the map's gain (its prediction's standard
    error at the station, for independent sensors)."""
    from .config import stations

    sts = {st.name: st.height_m for st in stations(cfg)}
    own = record.meta.get("plane_heights", {})
    if all(p in sts and own.get(p) in (None, sts[p]) for p in record.planes):
        return record
    z = np.array([own.get(p, sts.get(p, np.nan)) for p in record.planes], dtype=float)
    if np.any(np.isnan(z)):
        bad = [p for p, v in zip(record.planes, z, strict=True) if np.isnan(v)]
        raise ValueError(f"record planes {', '.join(bad)}: neither a station's nor a height_m")
    W = line_weights(z, np.array(list(sts.values())), pivots(cfg))
    xs = np.vstack([record.planes[p][0] for p in record.planes])
    ys = np.vstack([record.planes[p][1] for p in record.planes])
    out, gains = {}, []
    for name, w in zip(sts, W, strict=True):  # each plane's weight at this station
        out[name] = (w @ xs, w @ ys)
        gains.append(float(np.sqrt(np.sum(w * w))))
    noise = None if record.noise_m is None else record.noise_m * max(gains)
    from dataclasses import replace

    # every other channel as it was (the rings' and the housings' are the stations' already)
    return replace(record, planes=out, noise_m=noise,
                   meta={**record.meta, "mapped_from": list(record.planes), "plane_heights": {}})


def write_record(record: Record, path: str | Path) -> Path:
    """The record as CSV, Parquet or NetCDF (by the suffix), rotordrop's column names, written
    atomically."""
    from .runfile import atomic_write

    path = Path(path)
    df = record.frame()
    suffix = path.suffix.lower()
    if suffix == ".csv":
        atomic_write(path, lambda tmp: df.to_csv(tmp, index=False, float_format="%.10g"))
    elif suffix in (".parquet", ".pq"):
        atomic_write(path, lambda tmp: df.to_parquet(tmp, index=False))
    elif suffix == ".nc":
        atomic_write(path, lambda tmp: df.set_index("time_s").to_xarray().to_netcdf(
            tmp, engine="h5netcdf"))
    else:
        raise ValueError(f"{path}: a record is written as .csv, .parquet or .nc")
    return path


def synth_record(result, rate_hz: float, noise_m: float = 0.0, seed: int = 0,
                 quantum_m: float = 0.0, spin_noise_rad_s: float = 0.0,
                 accel_noise_m_s2: float = 0.0) -> Record:
    """A synthetic record of a rotordrop run: its journal x, y at every station and its spin
    speed, resampled at ``rate_hz`` (linear interpolation of the run's samples, which must be
    at least as dense), with white Gaussian sensor noise (``noise_m``, ``spin_noise_rad_s``,
    seeded) and the displacement sensors' quantisation step ``quantum_m``; the axial position
    and the inner rings' speeds where the run has them, and the housing accelerometers of the
    stations on a support (the housing velocity's slope at the run's samples, with
    ``accel_noise_m_s2``)."""
    ds = result.dataset
    t_run = ds["time"].values.astype(float)
    run_rate = (t_run.size - 1) / (t_run[-1] - t_run[0])
    if rate_hz > run_rate * (1 + 1e-9):
        raise ValueError(f"rate {rate_hz:g} Hz: above the run's output rate {run_rate:g} Hz "
                         "(run it with a higher output.rate_hz)")
    t = np.arange(t_run[0], t_run[-1], 1.0 / rate_hz)
    rng = np.random.default_rng(seed)
    names = [str(s) for s in ds["station"].values]

    def sensed(v: np.ndarray) -> np.ndarray:
        out = np.interp(t, t_run, v) + (rng.normal(0.0, noise_m, t.size) if noise_m else 0.0)
        return np.round(out / quantum_m) * quantum_m if quantum_m else out

    planes = {st: (sensed(ds["x"].values[:, k]), sensed(ds["y"].values[:, k]))
              for k, st in enumerate(names)}
    w = np.interp(t, t_run, ds["spin_speed"].values)
    if spin_noise_rad_s:
        w = w + rng.normal(0.0, spin_noise_rad_s, t.size)
    # the optional channels a machine may have: the axial position (a sensor like the others)
    # and the inner rings' speeds (tachometers like the spin's)
    z = sensed(ds["z"].values) if "z" in ds else None
    rings = {}
    if "inner_ring_speed" in ds:
        for k, st in enumerate(names):
            r = np.interp(t, t_run, ds["inner_ring_speed"].values[:, k])
            rings[st] = r + rng.normal(0.0, spin_noise_rad_s, t.size) if spin_noise_rad_s else r
    housings = {}
    if "support_vx" in ds:
        for k, st in enumerate(names):
            vx, vy = ds["support_vx"].values[:, k], ds["support_vy"].values[:, k]
            if not (np.all(np.isfinite(vx)) and np.any(vx != 0.0)):
                continue  # a rigidly mounted station's housing does not move
            housings[st] = tuple(
                np.interp(t, t_run, np.gradient(v, t_run))
                + (rng.normal(0.0, accel_noise_m_s2, t.size) if accel_noise_m_s2 else 0.0)
                for v in (vx, vy))
    return Record(t, w, planes, noise_m, {"source": "synthetic", "seed": seed,
                                          "rate_hz": rate_hz, "quantum_m": quantum_m}, z, rings,
                  housings)
