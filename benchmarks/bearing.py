"""Per-call cost of the compiled bearing force kernels (prints a table).

Run: .venv/bin/python benchmarks/bearing.py

The loops are compiled borrowed, as the kernels' callers are (``rotordrop._jit``; plain
``njit`` in a checkout from before borrowed kernels), and not cached: Numba's cache of a file
outside rotordrop's compiled packages is keyed by this file alone, so run against another
checkout (PYTHONPATH) it would serve the loops compiled against this one.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit as _numba_njit

from rotordrop import load_preset
from rotordrop.bearing.loads import pair_forces, row_forces_per_ball, row_forces_sjovall
from rotordrop.bearing.torque import row_friction_torque_Nm

try:
    import inspect

    from rotordrop import _jit

    BORROWED = "borrowed" in inspect.signature(_jit.njit).parameters
except ImportError:  # a checkout from before rotordrop._jit
    BORROWED = False


def njit(**kw):
    return _jit.njit(borrowed=True, **kw) if BORROWED else _numba_njit(**kw)


@njit()
def _loop_row(n, p):
    s = 0.0
    for i in range(n):
        s += row_forces_sjovall(1e-5 + 1e-12 * i, 2e-5, p, 0)[0]
    return s


@njit()
def _loop_pair(n, p):
    s = 0.0
    for i in range(n):
        s += pair_forces(1e-5 + 1e-12 * i, 2e-5, p, 0, 0)[0]
    return s


@njit()
def _loop_per_ball(n, p):
    s = 0.0
    for i in range(n):
        s += row_forces_per_ball(1e-5 + 1e-12 * i, 2e-5, p, 0, 0.0)[0]
    return s


@njit()
def _loop_torque(n, p):
    s = 0.0
    for i in range(n):
        s += row_friction_torque_Nm(523.0 + 1e-9 * i, 480.0, 2354.0, p, 0)
    return s


def main() -> None:
    bearing = load_preset("sun2021").machine.stations[0].bearing.bearing()
    p = np.array(getattr(bearing, "row", bearing).kernel_params)
    rows = [("row forces, Sjövall procedure", _loop_row, 2_000_000),
            ("duplex pair forces (2 rows)", _loop_pair, 2_000_000),
            ("row forces, per-ball sum (Z = 32)", _loop_per_ball, 200_000),
            ("Palmgren row torque M0 + M1", _loop_torque, 2_000_000)]
    print(f"{'kernel':40s} {'ns/call':>10s}")
    for name, fn, n in rows:
        fn(10, p)
        best = np.inf
        for _ in range(5):
            t = time.perf_counter()
            fn(n, p)
            best = min(best, time.perf_counter() - t)
        print(f"{name:40s} {best / n * 1e9:10.1f}")


if __name__ == "__main__":
    main()
