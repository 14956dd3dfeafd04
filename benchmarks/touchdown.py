"""Touchdown speed table, measured in one run (prints a table).

Run on one core: taskset -c 0 .venv/bin/python benchmarks/touchdown.py
"""

from __future__ import annotations

import resource
import time
import tracemalloc

import numpy as np
from numba import njit
from scipy.integrate import solve_ivp

from rotordrop import load_preset, simulate
from rotordrop.config import STEP_CAPS
from rotordrop.models.common import layout as L
from rotordrop.models.rigid_3dof.rhs import evaluate
from rotordrop.touchdown.pack import (
    absolute_tolerances,
    initial_mode,
    initial_state,
    pack_parameters,
    python_rhs,
)


# Not cached: numba checks a cached function against its own file only, so after an edit of
# the kernels a cached loop would time the right-hand side it was first compiled with.
@njit
def _rhs_loop(n, y, mode, p):
    dy = np.zeros(y.size)
    o = np.zeros(L.N_OBS)
    w = np.zeros(L.N_WORK)
    s = 0.0
    for _ in range(n):
        y[L.S_TH] += 1e-9
        evaluate(0.0, y, mode, p, dy, o, w)
        s += dy[L.S_VX]
    return s


def _best(fn, repeat=3):
    best = np.inf
    out = None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


def main() -> None:
    base = load_preset("sun2021")
    fwd = base.with_overrides({"auxiliary_bearing.friction_torque_coefficient": 0.1})
    bwd = base.with_overrides({"auxiliary_bearing.friction_torque_coefficient": 2.0})
    simulate(fwd.with_overrides({"stop.t_end_s": 0.01}))  # warm the compiled code

    t_fwd, r_fwd = _best(lambda: simulate(fwd), repeat=3)
    # The memory in a run of its own: tracing every allocation slows the Python side of a run
    # by half (0.67 s against 0.44 s for the 20 s run), so it is not the timed one.
    tracemalloc.start()
    simulate(fwd)
    peak_py = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    t_bwd, r_bwd = _best(lambda: simulate(bwd), repeat=3)

    # RHS cost in steady forward whirl (contact, cylinder slip, face stick, ring slipping).
    cfg = fwd
    p = pack_parameters(cfg)
    # (one value each: model A's station variables have a station dimension of one)
    end = r_fwd.dataset.isel(time=-1)
    y = np.array(end[[f[0] for f in L.STATE_FIELDS]].to_array().values).ravel()
    mode = np.array(end[[f[0] for f in L.MODE_FIELDS]].to_array().values, dtype=np.int64).ravel()
    assert y.size == len(L.STATE_FIELDS) and mode.size == len(L.MODE_FIELDS)  # one station
    _rhs_loop(10, y.copy(), mode, p)
    n = 2_000_000
    t_rhs, _ = _best(lambda: _rhs_loop(n, y.copy(), mode, p))

    # scipy RK45 driving the same compiled RHS through a Python wrapper, 50 ms after the drop.
    win = fwd.with_overrides({"stop.t_end_s": 0.05})
    t_ours, r_win = _best(lambda: simulate(win), repeat=5)
    t_kernel = min(simulate(win).stats["integration_wall_time_s"] for _ in range(5))
    y0 = initial_state(win)
    m0 = initial_mode(y0, p, 0.0)
    m0[L.MD_RC] = 1
    m0[L.MD_AC] = 1
    f = python_rhs(p, m0)
    atol = absolute_tolerances(win)
    t0 = time.perf_counter()
    sol = solve_ivp(f, (0.0, 0.05), y0, method="RK45", rtol=win.solver.rtol, atol=atol,
                    max_step=STEP_CAPS["inertial"][0])  # scipy steps in the inertial frame
    t_scipy = time.perf_counter() - t0

    # Model B beside model A: its own preset (two ABs, free centre of mass) and model A's
    # preset run as model B (one AB, free centre of mass).
    b_pre = load_preset("sun2021_b")
    simulate(b_pre.with_overrides({"stop.t_end_s": 0.01}))
    # By the paper's criterion its lower AB is in a backward rub at 0.5 s, which stops the run;
    # the dry-whip stop rule keeps this row the 20 s timing it has always been.
    b_20s = b_pre.with_overrides({"stop.backward_whirl_rule": "dry_whip"})
    t_b_fwd, r_b_fwd = _best(lambda: simulate(b_20s), repeat=2)
    t_b_bwd, r_b_bwd = _best(lambda: simulate(b_pre.with_overrides(
        {"auxiliary_bearing.friction_torque_coefficient": 2.0})), repeat=3)
    t_b_one, r_b_one = _best(lambda: simulate(fwd.with_overrides({"model": "B"})), repeat=2)

    flex_rows = _flexible_rows()

    s = r_fwd.summary
    rows = [
        ("20 s run, c_Tf = 0.1 (warm) [s]", f"{t_fwd:.3f}", "<= 1 (aim 0.3)"),
        ("c_Tf = 2 run to its stop [s]", f"{t_bwd:.3f}", "<= 0.2"),
        ("  c_Tf = 2 termination / t", f"{r_bwd.termination} / {r_bwd.stats['t_reached_s']:.2f} s", ""),
        ("accepted steps per simulated s (0.1)", f"{s['n_steps_accepted'] / 20:.0f}", ""),
        ("rejected / accepted (0.1)", f"{s['n_steps_rejected'] / s['n_steps_accepted']:.4f}", ""),
        ("RHS calls, 20 s run", f"{s['n_rhs_evaluations']}", ""),
        ("ns per RHS call (steady contact)", f"{t_rhs / n * 1e9:.0f}", ""),
        ("peak traced memory, 20 s run [MB]", f"{peak_py / 1e6:.0f}", "<= 500"),
        ("process max RSS [MB]", f"{resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e3:.0f}", ""),
        ("50 ms window: rotordrop [s]", f"{t_ours:.4f}", ""),
        ("50 ms window: compiled integration only [s]", f"{t_kernel:.4f}",
         f"nfev {r_win.summary['n_rhs_evaluations']}"),
        ("50 ms window: scipy RK45 + wrapper [s]", f"{t_scipy:.3f}", f"nfev {sol.nfev}"),
        ("scipy time per step [us]", f"{t_scipy / max(len(sol.t) - 1, 1) * 1e6:.1f}", ""),
        ("rotordrop time per step [us]", f"{t_kernel / r_win.summary['n_steps_accepted'] * 1e6:.2f}", ""),
        ("speed-up over the scipy path (simulate)", f"{t_scipy / t_ours:.0f}x", ">= 300x"),
        ("speed-up over the scipy path (kernel)", f"{t_scipy / t_kernel:.0f}x", ">= 300x"),
        ("model B, sun2021_b, 20 s at c_Tf = 0.1 [s]", f"{t_b_fwd:.3f}", "<= 1.5"),
        ("  whirl / accepted steps per simulated s",
         f"{r_b_fwd.summary['whirl_direction']} / {r_b_fwd.summary['n_steps_accepted'] / 20:.0f}", ""),
        ("model B, sun2021_b, c_Tf = 2 to its stop [s]", f"{t_b_bwd:.3f}",
         f"{r_b_bwd.termination} at {r_b_bwd.stats['t_reached_s']:.2f} s"),
        ("model B, sun2021 (one AB), 20 s at c_Tf = 0.1 [s]", f"{t_b_one:.3f}",
         r_b_one.summary["whirl_direction"]),
        *flex_rows,
    ]
    print(f"{'quantity':42s} {'value':>26s}   target")
    for name, val, tgt in rows:
        print(f"{name:42s} {val:>26s}   {tgt}")


def _flexible_rows() -> list[tuple[str, str, str]]:
    """Model flexible beside its rigid counterpart, 20 s each, side by side: the
    sun2021_flexible preset (sun2021_b's rotor as a 100 mm steel shaft with two disks, the same
    mass, inertias, stations and unbalance) with 8 and with its 16 fixed-interface modes, and
    sun2021_b itself, each with the dry-whip stop rule (as model B's row above)."""
    rule = {"stop.backward_whirl_rule": "dry_whip"}
    rigid = load_preset("sun2021_b").with_overrides(rule)
    rows = []
    t_r, r_r = _best(lambda: simulate(rigid), repeat=2)
    per_r = t_r / r_r.stats["t_reached_s"]
    for n in (8, 16):
        flex = load_preset("sun2021_flexible").with_overrides({**rule, "machine.rotor.n_modes": n})
        simulate(flex.with_overrides({"stop.t_end_s": 0.01}))
        t_f, r_f = _best(lambda flex=flex: simulate(flex), repeat=2)
        rows += [
            (f"sun2021_flexible, {n} modes, 20 s [s]", f"{t_f:.3f}",
             f"{r_f.termination} at {r_f.stats['t_reached_s']:.2f} s, "
             f"{r_f.summary['whirl_direction']}, {r_f.summary['n_steps_accepted']} steps"),
            ("  flexible / rigid, per simulated second",
             f"{(t_f / r_f.stats['t_reached_s']) / per_r:.2f}", "<= 5" if n == 8 else ""),
        ]
    return [("sun2021_b (its rigid counterpart), 20 s [s]", f"{t_r:.3f}",
             f"{r_r.termination} at {r_r.stats['t_reached_s']:.2f} s, "
             f"{r_r.summary['whirl_direction']}, {r_r.summary['n_steps_accepted']} steps"), *rows]


if __name__ == "__main__":
    main()
