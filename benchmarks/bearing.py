"""Per-call cost of the compiled bearing force kernels (prints a table).

Run: .venv/bin/python benchmarks/bearing.py

The loops are compiled as the kernels' callers are (borrowed, ``rotordrop._jit``; a checkout
from before borrowed kernels compiles them as plain ``njit``): a kernel called from code that
counts references is not inlined there, and would be timed with a call's cost it never has
in a run.
"""

from __future__ import annotations

import time

import numpy as np
from numba import njit as _numba_njit

from rotordrop import load_preset

try:
    from rotordrop._jit import njit as _rd_njit

    _rd_njit(borrowed=True)  # a checkout before borrowed kernels refuses the keyword

    def njit(**kw):
        return _rd_njit(borrowed=True, **kw)
except TypeError:
    njit = _numba_njit
from rotordrop.bearing.loads import pair_forces, row_forces_per_ball, row_forces_sjovall
from rotordrop.bearing.torque import row_friction_torque_Nm


@njit(cache=True)
def _loop_row(n, p):
    s = 0.0
    for i in range(n):
        s += row_forces_sjovall(1e-5 + 1e-12 * i, 2e-5, p, 0)[0]
    return s


@njit(cache=True)
def _loop_pair(n, p):
    s = 0.0
    for i in range(n):
        s += pair_forces(1e-5 + 1e-12 * i, 2e-5, p, 0, 0)[0]
    return s


@njit(cache=True)
def _loop_per_ball(n, p):
    s = 0.0
    for i in range(n):
        s += row_forces_per_ball(1e-5 + 1e-12 * i, 2e-5, p, 0, 0.0)[0]
    return s


@njit(cache=True)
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
