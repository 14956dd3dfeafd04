"""What a worker does with one case: simulate, optionally write its run file, return its row.

Plain module-level functions of picklable arguments, so the same code runs in-process, in a
local process pool and on Dask workers.
"""

from __future__ import annotations

import time
import traceback
from pathlib import Path
from typing import Any

from ..analysis.table import summary_row
from ..config import Config
from .spec import Case

TIMING_COLUMNS = ("wall_time_s", "case_wall_time_s", "worker")


def _die_with_parent() -> None:
    """Linux: a worker whose parent is killed (even by SIGKILL) is killed too, instead of
    lingering on its task queue forever."""
    import signal
    import sys

    if not sys.platform.startswith("linux"):
        return
    try:
        import ctypes

        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
    except (OSError, AttributeError):
        pass


def warm() -> bool:
    """Load (or compile) the kernels once per worker before cases start."""
    from ..api import simulate
    from ..presets import load_preset

    simulate(load_preset("sun2021").with_overrides({"stop.t_end_s": 2e-3, "output.progress_segments": 1}))
    return True


def _exit_on_sigterm(signum, frame) -> None:
    raise SystemExit(128 + signum)  # unwinds, so a run file being written is removed


def init_worker() -> None:
    """Process-pool initializer: tie the worker's life to its parent, turn SIGTERM into a clean
    exit (no half-written temporary file stays behind), then warm the kernels."""
    import signal

    _die_with_parent()
    signal.signal(signal.SIGTERM, _exit_on_sigterm)
    warm()


def run_case(case: Case, out_dir: str | None, write_runs: bool) -> dict[str, Any]:
    """Simulate one case; a Python error becomes a row with ``termination = "error"``."""
    import os

    from ..api import simulate
    from ..runfile import save_result

    t0 = time.perf_counter()
    row: dict[str, Any] = {"case_index": case.index, "case_id": case.case_id, "seed": case.seed}
    row.update(case.overrides)
    try:
        cfg = Config.model_validate_json(case.config_json)
        res = simulate(cfg)
        row["run_file"] = ""
        if write_runs and out_dir is not None:
            save_result(res, Path(out_dir) / "cases" / f"{case.case_id}.nc",
                        command=f"rotordrop sweep case {case.index}")
            row["run_file"] = f"cases/{case.case_id}.nc"  # relative to the study folder
        row.update(summary_row(res.summary))
        res.close()
        row["status"] = ("numerical_failure" if res.is_numerical_failure
                         else "ok" if res.is_valid else "invalid")
        row["error"] = ""
    except Exception as exc:  # recorded, not lost: the study goes on
        row["termination"] = "error"
        row["status"] = "error"
        row["error"] = f"{exc.__class__.__name__}: {exc}\n{traceback.format_exc(limit=3)}"
    row["case_wall_time_s"] = time.perf_counter() - t0
    row["worker"] = f"{os.uname().nodename}:{os.getpid()}"
    return row


def lost_row(case: Case, reason: str) -> dict[str, Any]:
    """The row of a case whose worker died twice."""
    return {"case_index": case.index, "case_id": case.case_id, "seed": case.seed,
            **case.overrides, "termination": "worker_lost", "status": "error", "error": reason}
