"""The compiled kernels built ahead of a first run (``rotordrop warm-cache``; ``make``'s install
step runs it).

Numba compiles the integrator once per model, on the first run that needs it, and keeps the
machine code on disk (``cache=True``): a first run after an install would otherwise spend half a
minute compiling before its first step. Warming runs a few milliseconds of each model's own
preset, so that the cache holds every model's integrator before a user's first run; a first
run then costs the cache's loading, about 2 s (benchmarks/first_run.py measures both).
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor

# Each model's integrator is compiled by a run of a preset that uses it.
WARM_PRESETS: dict[str, str] = {"rigid_3dof": "sun2021", "rigid_5dof": "sun2021_b",
                                "flexible": "sun2021_flexible"}
WARM_T_END_S = 0.002


def _warm_one(model: str) -> float:
    """Seconds to build (or load) ``model``'s kernels by a short run of its preset."""
    from .api import simulate
    from .presets import load_preset

    t0 = time.perf_counter()
    simulate(load_preset(WARM_PRESETS[model]).with_overrides({"stop.t_end_s": WARM_T_END_S}))
    return time.perf_counter() - t0


def warm_cache(models: list[str] | None = None, jobs: int = 1) -> dict[str, float]:
    """Build the compiled kernels of ``models`` (all that run from case files by default) into
    numba's on-disk cache, ``jobs`` processes at a time: model name → seconds it took (a cache
    already warm takes about as long as its loading). One at a time is the default: on the
    2-core development machine two compiles side by side took 2.6 times as long each (model B
    389 s against 150 s alone)."""
    models = list(WARM_PRESETS) if models is None else models
    if bad := [m for m in models if m not in WARM_PRESETS]:
        raise ValueError(f"models {', '.join(bad)}: allowed {', '.join(WARM_PRESETS)}")
    if not models:
        return {}
    if jobs <= 1 or len(models) == 1:
        return {m: _warm_one(m) for m in models}
    with ProcessPoolExecutor(max_workers=min(jobs, len(models))) as pool:
        return dict(zip(models, pool.map(_warm_one, models), strict=True))
