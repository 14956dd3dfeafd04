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

    ``progress`` and ``run_file`` are those of
    :func:`rotordrop.touchdown.driver.run_touchdown` (progress points and bounded memory
    change no number; a large run streams into its run file as it goes).
    """
    from .analysis.summary import analyse_run
    from .touchdown.driver import run_touchdown

    return run_touchdown(cfg, progress=progress, run_file=run_file, analyse=analyse_run)
