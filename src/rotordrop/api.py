"""The public entry point of one simulation: the solver's run, then the analysis."""

from __future__ import annotations

from pathlib import Path

from .config import Config
from .touchdown.driver import ProgressCallback
from .touchdown.result import Result


def simulate(cfg: Config, *, progress: ProgressCallback | bool | None = None,
             run_file: str | Path | None = None) -> Result:
    """Simulate one touchdown and judge it. Termination is a value (``Result.termination``),
    not an exception; ``summary["valid_result"]`` is False, with ``invalid_reasons``, for a
    run that failed numerically or broke an invariant (energy balance, contact state against
    geometry, dissipation signs, ...).

    ``progress`` is a callable ``(t_now, t_end)`` called ``solver.segments`` times over the run,
    or ``True`` for a tqdm bar over simulated time. The kernel returns to Python at those points
    (and at the whirl check) without ending a step there, so neither changes a number.

    Memory stays bounded: the kernel's output buffers are emptied as the run goes, into memory
    while the planned output is below ``solver.output_in_memory_mb``, else into a NetCDF file
    that the result's dataset then reads lazily. ``run_file``: write the run file there
    (atomically, as ``save_result`` does); a large run streams into it directly.
    """
    from .analysis.summary import analyse_run
    from .touchdown.driver import run_touchdown

    return run_touchdown(cfg, progress=progress, run_file=run_file, analyse=analyse_run)
