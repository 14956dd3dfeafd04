"""Run files: one self-describing NetCDF-4 file per touchdown, written atomically.

The file is plain NetCDF-4/HDF5 (xarray + h5netcdf, gzip-compressed, lossless), readable by
any NetCDF or HDF5 reader. Global attributes carry what a reviewer needs without rotordrop:
package version, the complete validated case (TOML text and exact JSON), parameter set and
provenance, solver settings and statistics, termination and summary (JSON strings where the
value is not a scalar).
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
import uuid
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ._version import __version__
from .casefile import config_to_toml
from .presets import case_provenance
from .touchdown import output
from .touchdown.output import CHUNK_ROWS, Digests, open_lazily
from .touchdown.result import Result

# Global attributes that rotordrop adds on saving and takes back off on loading, so that the
# loaded dataset is identical to the saved one.
_RUN_ATTRS = (
    "history", "references", "rotordrop_version", "case_toml", "config_json", "provenance_json",
    "solver_settings_json", "solver_statistics_json", "termination", "summary_json",
    "valid_result", "data_sha256", "record_sha256",
)


def data_digest(ds: xr.Dataset) -> str:
    """SHA-256 over every variable's name, dtype, shape and the SHA-256 of its bytes, in name
    order: a changed sample anywhere changes it. Read block by block (bounded memory); a run
    written as it went digests its blocks on the way to the same value."""
    d = Digests()
    for name in sorted(ds.variables):
        var = ds.variables[name]
        n = var.shape[0] if var.ndim else 1
        if n == 0:
            d.update(name, np.zeros(0, dtype=var.dtype))
        step = output.BLOCK_ROWS
        for a in range(0, n, step):
            d.update(name, np.asarray(var[a : a + step].values if var.ndim else var.values))
    return d.hexdigest()


def _data_digest_v1(ds: xr.Dataset) -> str:
    """The digest of run files written before the block-wise digest: one hash over every
    variable's header and bytes in name order (fed block by block, so any length fits)."""
    h = hashlib.sha256()
    for name in sorted(ds.variables):
        var = ds.variables[name]
        h.update(f"{name}|{np.dtype(var.dtype).str}|{tuple(var.shape)}|".encode())
        n = var.shape[0] if var.ndim else 0
        if not var.ndim:
            h.update(np.ascontiguousarray(var.values).tobytes())
        for a in range(0, n, output.BLOCK_ROWS):
            h.update(np.ascontiguousarray(var[a : a + output.BLOCK_ROWS].values).tobytes())
    return h.hexdigest()


def marked_valid(attrs: dict[str, Any]) -> bool:
    """The file's validity marker: ``valid_result`` = 1 (or "true", as files before the integer
    flag wrote it); anything else, or none, means not valid."""
    v = attrs.get("valid_result")
    if isinstance(v, str):
        return v == "true"
    if isinstance(v, np.ndarray) and v.size == 1:
        v = v.reshape(())[()]
    return isinstance(v, (int, np.integer)) and not isinstance(v, bool) and int(v) == 1


def record_digest(attrs: dict[str, Any]) -> str:
    """SHA-256 over what a reader trusts besides the data: case, statistics, termination,
    summary and validity marker."""
    h = hashlib.sha256()
    for key in ("config_json", "solver_statistics_json", "termination", "summary_json",
                "valid_result", "data_sha256"):
        h.update(f"{key}={attrs.get(key, '')}\n".encode())
    return h.hexdigest()


def _json(value: Any) -> str:
    # allow_nan keeps NaN metrics (e.g. a transition time that does not exist) exact on reload.
    return json.dumps(value, sort_keys=True, allow_nan=True)


def run_attributes(result: Result, command: str | None = None) -> dict[str, str]:
    from .presets import available_presets, preset_citation

    cfg = result.config
    refs = [preset_citation(cfg.parameter_set)] if cfg.parameter_set in available_presets() else []
    refs.append(f"rotordrop {__version__} touchdown model: docs/model.md of the rotordrop source")
    now = datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ")
    cmd = command if command is not None else " ".join(Path(a).name if i == 0 else a
                                                       for i, a in enumerate(sys.argv))
    return {
        "history": f"{now} rotordrop {__version__}: {cmd}",
        "references": "\n".join(refs),
        "rotordrop_version": __version__,
        "case_toml": config_to_toml(cfg),
        "config_json": cfg.model_dump_json(),
        "provenance_json": _json(case_provenance(cfg)),
        "solver_settings_json": _json(cfg.solver.model_dump(mode="json")),
        "solver_statistics_json": _json(result.stats),
        "termination": result.termination,
        # An integer flag (CF style; files before it wrote "true"/"false", still read).
        "valid_result": np.int8(1 if result.is_valid else 0),
        "summary_json": _json(result.summary),
    }


def _encoding(ds: xr.Dataset) -> dict[str, dict[str, Any]]:
    enc: dict[str, dict[str, Any]] = {}
    for name, var in ds.variables.items():
        e: dict[str, Any] = {"zlib": True, "complevel": 1, "shuffle": True}  # ~level 4 size, faster
        if var.dtype.kind == "f":
            e["_FillValue"] = None  # no fill value: every stored number is a real sample
        enc[name] = e
    return enc


def atomic_write(path: Path, write) -> Path:
    """Call ``write(tmp_path)`` on a temporary file beside ``path``, then rename it into place.

    An interruption (Ctrl-C included) at any point leaves no file under the final name and no
    temporary file behind.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.parent / f".{path.name}.{uuid.uuid4().hex[:12]}.part"
    try:
        write(Path(tmp))
        with open(tmp, "rb") as fh:
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def save_result(result: Result, path: str | Path, *, command: str | None = None) -> Path:
    """Write ``result`` as a NetCDF-4 run file, atomically.

    A numerical failure is written too (its history is what one debugs), but with
    ``valid_result = 0`` and the failure as ``termination``, so that no reader mistakes
    it for a valid run; ``load_result`` refuses it unless asked with ``allow_invalid``. A
    lazily read dataset (a long run) is copied block by block."""
    attrs = run_attributes(result, command)
    attrs["data_sha256"] = result.store_digest or data_digest(result.dataset)
    attrs["record_sha256"] = record_digest(attrs)
    ds = result.dataset
    lazy = any(not v._in_memory for v in ds.variables.values())
    if lazy or ds.sizes.get("time", 0) > 4 * CHUNK_ROWS:
        # A long or lazily read run: copied block by block, never whole in memory.
        return atomic_write(Path(path), lambda tmp: _write_blockwise(ds, tmp, attrs))
    ds = ds.copy()
    ds.attrs = {**ds.attrs, **attrs}
    enc = _encoding(ds)
    return atomic_write(Path(path), lambda tmp: ds.to_netcdf(tmp, engine="h5netcdf", encoding=enc))


def _write_blockwise(ds: xr.Dataset, tmp: Path, attrs: dict[str, Any]) -> None:
    """A run's dataset as a NetCDF-4 file (gzip level 1, shuffle), read and written in blocks
    of ``BLOCK_ROWS`` samples (the layout ``simulate`` streams a long run in)."""
    import h5netcdf

    from .touchdown.output import COMPRESSION

    n = ds.sizes.get("time", 0)
    with h5netcdf.File(tmp, "w") as f:
        f.dimensions["time"] = n
        for dim in ds.dims:
            if dim != "time":  # the contact log grows as it is copied; the stations are fixed
                f.dimensions[dim] = None if dim == "contact" else ds.sizes[dim]
        names = ["time", *(k for k in ds.variables if k != "time")]
        for name in names:
            var = ds.variables[name]
            dim = var.dims[0]
            size = var.shape[0]
            if var.dtype.kind in "OUS":  # text (the station names), small
                import h5py

                out = f.create_variable(name, var.dims, dtype=h5py.string_dtype())
                out[:] = np.array([str(v) for v in var.values], dtype=object)
                out.attrs.update(var.attrs)
                continue
            chunk = max(min(CHUNK_ROWS if dim == "time" else 4096, max(size, 1)), 1)
            out = f.create_variable(name, var.dims, var.dtype, chunks=(chunk, *var.shape[1:]),
                                    **COMPRESSION)
            out.attrs.update(var.attrs)
            if dim == "contact" and size:
                f.resize_dimension(dim, size)
            step = output.BLOCK_ROWS
            for a in range(0, size, step):
                out[a : a + step] = np.asarray(var[a : a + step].values)
        f.attrs.update({**ds.attrs, **attrs})


def finish_streamed_run_file(result: Result, tmp: Path, path: Path, digest: str,
                             command: str | None = None) -> Path:
    """Complete a run file that ``simulate`` wrote as the run went (``tmp``, beside ``path``):
    add the run's record and digests, then rename it into place (atomically)."""
    import h5netcdf

    attrs = run_attributes(result, command)
    attrs["data_sha256"] = digest
    attrs["record_sha256"] = record_digest(attrs)
    with h5netcdf.File(tmp, "a") as f:
        f.attrs.update(attrs)
    with open(tmp, "rb") as fh:
        os.fsync(fh.fileno())
    os.replace(tmp, path)
    return path


REQUIRED_VARIABLES = ("spin_speed", "whirl_angle", "inner_ring_speed", "normal_force_peak",
                      "radial_contact", "z")


def load_result(path: str | Path, *, allow_invalid: bool = False) -> Result:
    """The ``Result`` saved in a run file: config, dataset, termination, stats and summary.

    The dataset is read lazily: only what is asked for is read, so a run of any
    length loads in bounded memory (``Result.close`` releases the file). The file's digests of
    its data and of its record are checked: a file changed after it was written, one without a
    valid marker, or one that holds a numerical failure or a broken invariant is refused
    (``ValueError``) unless ``allow_invalid``; then its summary says why it is not valid, and so
    does every report made from it."""
    try:
        ds = open_lazily(Path(path))
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"not a valid rotordrop run file: {path} ({exc.__class__.__name__}: "
                         f"{exc})") from None
    try:
        return _checked_result(ds, path, allow_invalid)
    except BaseException:
        ds.close()
        raise


def _checked_result(ds: xr.Dataset, path: str | Path, allow_invalid: bool) -> Result:
    attrs = dict(ds.attrs)
    missing = [k for k in ("config_json", "termination", "summary_json", "solver_statistics_json")
               if k not in attrs]
    if missing:
        raise ValueError(f"not a valid rotordrop run file: {path} (missing attributes {missing})")
    absent = [v for v in REQUIRED_VARIABLES if v not in ds.variables]
    if absent or "time" not in ds.coords:
        raise ValueError(f"not a valid rotordrop run file: {path} (missing variables "
                         f"{absent or ['time']})")
    try:
        from .casefile import config_from_data

        cfg = config_from_data(json.loads(attrs["config_json"]))
        stats = json.loads(attrs["solver_statistics_json"])
        summary = json.loads(attrs["summary_json"])
    except ValueError as exc:
        raise ValueError(f"not a valid rotordrop run file: {path} (unreadable record: "
                         f"{str(exc).splitlines()[0]})") from None
    if not isinstance(summary, dict) or not isinstance(stats, dict):
        raise ValueError(f"not a valid rotordrop run file: {path} (its summary and statistics "
                         "must be tables)")
    tampered = []
    if "data_sha256" not in attrs and "record_sha256" not in attrs:
        tampered.append("it carries no digests (written by a rotordrop before they existed), so "
                        "it cannot be verified")
    else:
        if (attrs.get("data_sha256") != data_digest(ds)
                and attrs.get("data_sha256") != _data_digest_v1(ds)):
            tampered.append("its data do not match the digest written with them")
        if attrs.get("record_sha256") != record_digest(attrs):
            tampered.append("its case, summary or validity marker do not match the digest "
                            "written with them")
    if tampered:
        if not allow_invalid:
            raise ValueError(f"{path}: the run file cannot be trusted ({'; '.join(tampered)}); "
                             "load_result(..., allow_invalid=True) reads it anyway")
        summary["valid_result"] = False
        summary["invalid_reasons"] = [*summary.get("invalid_reasons", []),
                                      *(f"run file: {t}" for t in tampered)]
    if not marked_valid(attrs) and not allow_invalid:
        why = ""
        try:
            why = "; ".join(json.loads(attrs["summary_json"]).get("invalid_reasons") or [])
        except (ValueError, AttributeError):
            pass
        raise ValueError(f"{path} does not hold a valid result (termination {attrs['termination']}"
                         f"{': ' + why if why else ''}); load_result(..., allow_invalid=True) reads "
                         "it anyway")
    if not marked_valid(attrs):
        summary["valid_result"] = False
    ds.attrs = {k: v for k, v in attrs.items() if k not in _RUN_ATTRS}
    for var in ds.variables.values():
        var.encoding = {}
    # A file written before the station dimension reads as one written today (checked first
    # against its own digests, as it was written).
    ds = output.with_station_dimension(ds, cfg)
    return Result(cfg, ds, str(attrs["termination"]), stats, summary)
