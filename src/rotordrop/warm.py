"""The compiled kernels built ahead of a first run (``rotordrop warm-cache``; ``make``'s install
step runs it for model A).

Numba compiles the integrator once per model, on the first run that needs it, and keeps the
machine code on disk (``cache=True``): a first run after an install would otherwise spend
half a minute (model A) to minutes (model B) compiling before its first step. Warming runs a
few milliseconds of each model's own preset, so that the cache holds its integrator before a
user's first run. That first run then loads the cache instead: 4.0 s for model A's 0.5 s drop
with its run file, the import included, against 32 s with the cache empty
(benchmarks/first_run.py).

The models are warmed one at a time: the 2-core development machine's two CPUs behave like
the two threads of one core (two compiles side by side took 2.6 times as long each), and
numba's cache index has no lock against two processes saving at once.
"""

from __future__ import annotations

import time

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


def warm_cache(models: list[str] | None = None) -> dict[str, float]:
    """Build the compiled kernels of ``models`` (all that run from case files by default; each
    once) into numba's on-disk cache: model name → seconds it took (a cache already warm
    takes about as long as its loading)."""
    models = list(WARM_PRESETS) if models is None else list(dict.fromkeys(models))
    if bad := [m for m in models if m not in WARM_PRESETS]:
        raise ValueError(f"models {', '.join(bad)}: allowed {', '.join(WARM_PRESETS)}")
    return {m: _warm_one(m) for m in models}
