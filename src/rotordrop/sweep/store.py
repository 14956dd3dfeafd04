"""A study's folder: ``sweep.json`` (what was asked), ``cases/`` (one row per finished case,
plus its run file) and ``summary.parquet`` (one row per case, provenance in its metadata).

Every file is written atomically, so a study killed at any point keeps every finished case,
and ``--resume`` continues from what is on disk.
"""

from __future__ import annotations

import json
import os
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import pandas as pd

from .._version import __version__
from ..config import Config, force_windows
from ..runfile import atomic_write, case_provenance
from .spec import Case, SweepSpec

MANIFEST = "sweep.json"
TABLE = "summary.parquet"


def _dumps(v: Any) -> str:
    return json.dumps(v, sort_keys=True, allow_nan=True, default=float)


def write_manifest(out: Path, base: Config, spec: SweepSpec, cases: list[Case]) -> None:
    data = {
        "rotordrop_version": __version__,
        "created": datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        "parameter_set": base.parameter_set,
        "case_name": base.case_name,
        "base_config": json.loads(base.model_dump_json()),
        "spec": json.loads(spec.model_dump_json()),
        "n_cases": len(cases),
        "cases": [{"index": c.index, "case_id": c.case_id, "seed": c.seed, "overrides": c.overrides}
                  for c in cases],
    }
    text = _dumps(data)
    atomic_write(out / MANIFEST, lambda tmp: tmp.write_text(text))


def read_manifest(out: Path) -> dict[str, Any]:
    p = out / MANIFEST
    if not p.exists():
        raise ValueError(f"{out} holds no study ({MANIFEST} is missing)")
    try:
        m = json.loads(p.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{p}: not a readable study manifest ({exc.__class__.__name__})") from None
    if not isinstance(m, dict) or not {"base_config", "spec", "cases"} <= set(m):
        raise ValueError(f"{p}: not a rotordrop study manifest")
    return m


def check_same_study(out: Path, base: Config, spec: SweepSpec) -> None:
    """Refuse to resume a folder that holds a different study."""
    m = read_manifest(out)
    from ..casefile import config_from_data
    from .spec import with_effective_step_policy

    try:  # a study begun before schema 2 holds its base case in schema 1
        old_cfg = config_from_data(m["base_config"])
        old = json.loads(old_cfg.model_dump_json())
        with_effective_step_policy(old, old_cfg)  # the steps it was computed with
    except ValueError:
        old = None
    new = json.loads(base.model_dump_json())
    with_effective_step_policy(new, base)
    for d in (old, new):
        if d is None:
            continue
        d.pop("name", None)  # what the case is called
        for key in ("progress_segments", "in_memory_mb", "contact_log"):  # never change a number
            d.get("output", {}).pop(key, None)
    if old != new or m["spec"] != json.loads(spec.model_dump_json()):
        from ..config import PRE_SPIN_FRAME_SOLVER, flatten_dotted

        keys = []
        if old is not None:
            a, b = dict(flatten_dotted(old)), dict(flatten_dotted(new))
            keys = sorted(k for k in set(a) | set(b) if a.get(k, None) != b.get(k, None))
        why = f" (the base case differs in {', '.join(keys[:8])})" if keys else ""
        hint = ""
        if "solver.frame" in keys:
            policy = ", ".join(f"solver.{k} = {v!r}" for k, v in PRE_SPIN_FRAME_SOLVER.items())
            hint = f"; a study begun before the spin frame resumes with its step policy stated: {policy}"
        raise ValueError(f"{out} holds a different study (its base case or sweep spec "
                         f"differ){why}; use another output folder, or the same case and spec to "
                         f"resume{hint}")


def remove_stale_temporaries(out: Path) -> None:
    """Temporary files of writes that a killed process never finished (ours only: '.*.part')."""
    for p in (out / "cases").glob(".*.part"):
        p.unlink(missing_ok=True)


def row_path(out: Path, case_id: str) -> Path:
    return out / "cases" / f"{case_id}.json"


def write_row(out: Path, row: dict[str, Any]) -> None:
    text = _dumps(row)
    atomic_write(row_path(out, row["case_id"]), lambda tmp: tmp.write_text(text))


def rekey_rows(out: Path, cases: list[Any]) -> int:
    """Rows recorded under the id their case had when the study was written, moved to the id
    it has now (the study is the same: ``check_same_study`` passed, so the manifest's case k is
    this plan's case k). A case's id changes when a rotordrop drops settings that changed no
    number (schema 1's ignored model-B keys under model A). Returns how many moved."""
    old_ids = {int(c["index"]): c["case_id"] for c in read_manifest(out)["cases"]
               if isinstance(c, dict) and "index" in c and "case_id" in c}
    moved = 0
    for c in cases:
        old = old_ids.get(c.index)
        if old is None or old == c.case_id or not row_path(out, old).exists():
            continue
        if row_path(out, c.case_id).exists():
            # Two former cases that now are one (they differed only in ignored settings): the
            # one is recorded; the other's row is kept beside it, out of the study's rows.
            row_path(out, old).rename(row_path(out, old).with_suffix(".json.replaced"))
            continue
        try:
            row = json.loads(row_path(out, old).read_text())
        except (OSError, json.JSONDecodeError):
            continue
        if not isinstance(row, dict) or row.get("case_id") != old:
            continue
        row["case_id"] = c.case_id
        write_row(out, row)
        row_path(out, old).unlink()
        moved += 1
    return moved


def finished_rows(out: Path, case_ids: set[str] | None = None,
                  retry_failed: bool = False) -> dict[str, dict[str, Any]]:
    """case id → row of every case recorded on disk that counts as finished: a lost worker is
    never a result (the case runs again), nor, with ``retry_failed``, an error. A row that
    does not belong to the study is refused, naming its file."""
    rows = {}
    for p in sorted((out / "cases").glob("*.json")):
        try:
            row = json.loads(p.read_text())
        except (OSError, json.JSONDecodeError):
            continue  # unreadable (a write that never finished): the case is computed again
        cid = row.get("case_id") if isinstance(row, dict) else None
        if cid is None or p.stem != cid or (case_ids is not None and cid not in case_ids):
            raise ValueError(f"{p}: a row that does not belong to this study; move it out of "
                             f"{out / 'cases'} to resume")
        if row.get("termination") == "worker_lost":
            continue
        if retry_failed and row.get("status") != "ok":
            continue
        rows[cid] = row
    return rows


LOCK = ".lock"


def take_lock(out: Path) -> Path:
    """Claim the study folder for this process (its pid in ``.lock``); a folder held by a live
    process is refused with that pid, a lock left by a dead one is taken over."""
    out.mkdir(parents=True, exist_ok=True)
    path = out / LOCK
    for _ in range(2):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            try:
                pid = int(path.read_text().strip() or "0")
            except (OSError, ValueError):
                pid = 0
            if pid > 0 and pid != os.getpid() and _alive(pid):
                raise ValueError(f"{out} is in use by another rotordrop sweep (process {pid}); "
                                 "wait for it, or stop it") from None
            path.unlink(missing_ok=True)  # left behind by a process that is gone
            continue
        with os.fdopen(fd, "w") as fh:
            fh.write(f"{os.getpid()}\n")
        return path
    raise ValueError(f"{out}: cannot take the study lock {path}")


def release_lock(path: Path) -> None:
    path.unlink(missing_ok=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def table_metadata(base: Config, spec: SweepSpec) -> dict[str, str]:
    return {
        "rotordrop_version": __version__,
        "parameter_set": base.parameter_set,
        "case_name": base.case_name,
        "base_config_json": base.model_dump_json(),
        "sweep_spec_json": spec.model_dump_json(),
        "provenance_json": _dumps(case_provenance(base)),
        "force_windows_s": _dumps(force_windows(base)),
    }


def build_table(cases: list[Case], rows: dict[str, dict[str, Any]]) -> pd.DataFrame:
    """One row per case (in index order) for every case with a recorded row."""
    records = []
    for c in cases:
        r = rows.get(c.case_id)
        if r is None:
            continue
        rec = dict(r)
        rec["case_index"] = c.index  # a repeated config shares its id and its row
        rec["seed"] = c.seed
        rec.update(c.overrides)
        records.append(rec)
    df = pd.DataFrame.from_records(records)
    if len(df):
        df = df.sort_values("case_index").reset_index(drop=True)
    return df


def write_table(out: Path, df: pd.DataFrame, metadata: dict[str, str]) -> Path:
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.Table.from_pandas(df, preserve_index=False)
    meta = dict(table.schema.metadata or {})
    meta.update({f"rotordrop.{k}".encode(): v.encode() for k, v in metadata.items()})
    table = table.replace_schema_metadata(meta)
    return atomic_write(out / TABLE, lambda tmp: pq.write_table(table, tmp))


def load_sweep_table(path: str | Path) -> pd.DataFrame:
    """``summary.parquet`` of a study (folder or file) with its rotordrop metadata in ``attrs``."""
    import pyarrow.parquet as pq

    p = Path(path)
    if p.is_dir():
        p = p / TABLE
    table = pq.read_table(p)
    df = table.to_pandas()
    meta = {k.decode(): v.decode() for k, v in (table.schema.metadata or {}).items()
            if k.startswith(b"rotordrop.")}
    df.attrs = {k.removeprefix("rotordrop."): v for k, v in meta.items()}
    if "force_windows_s" in df.attrs:
        df.attrs["force_windows_s"] = json.loads(df.attrs["force_windows_s"])
    return df


def windowed_long(df: pd.DataFrame) -> pd.DataFrame:
    """The windowed metrics of a study table (the ``…_by_window…[i]`` columns) as one tidy long table: a row
    per case, metric and force window, with the window's bounds (``force_windows_s`` of the
    table's metadata)."""
    import re

    pattern = re.compile(r"^(?P<metric>.+)\[(?P<i>\d+)\]$")
    windows = df.attrs.get("force_windows_s", [])
    cols = [(c, m["metric"], int(m["i"])) for c in df.columns
            if (m := pattern.match(str(c))) and "_by_window" in m["metric"]]
    rows = []
    ids = df["case_id"] if "case_id" in df else pd.Series(range(len(df)))
    for col, metric, i in cols:
        a, b = (windows[i] if i < len(windows) else (float("nan"), float("nan")))
        rows.append(pd.DataFrame({"case_id": ids.values, "metric": metric, "window": i,
                                  "window_start_s": float(a), "window_end_s": float(b),
                                  "value": pd.to_numeric(df[col], errors="coerce").values}))
    if not rows:
        return pd.DataFrame(columns=["case_id", "metric", "window", "window_start_s",
                                     "window_end_s", "value"])
    return pd.concat(rows, ignore_index=True)
