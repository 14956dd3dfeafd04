"""Steps in the spin frame beside steps in the inertial frame, case by case, in one run (prints
a table): accepted and rejected steps, right-hand-side calls and the best wall time of each, for
model A's forward and backward drops of ``sun2021`` and model B's ``sun2021_b`` (a backward
rub run 20 s under the dry-whip rule, and c_Tf = 2 to its stop). The inertial rows use the
inertial frame's own caps (``config.STEP_CAPS``): the policy of rotordrop before the spin
frame.

Run on one core: taskset -c 0 .venv/bin/python benchmarks/frame.py
"""

from __future__ import annotations

import time

from rotordrop import load_preset, simulate

CTF = "auxiliary_bearing.friction_torque_coefficient"
CASES = {
    "A, c_Tf = 0.1, 20 s": ("sun2021", {CTF: 0.1}),
    "A, c_Tf = 2 to its stop": ("sun2021", {CTF: 2.0}),
    "B, sun2021_b 20 s, dry-whip rule": ("sun2021_b", {"stop.backward_whirl_rule": "dry_whip"}),
    "B, sun2021_b, c_Tf = 2 to its stop": ("sun2021_b", {CTF: 2.0}),
}
FRAMES = {"spin": {"solver.frame": "spin"}, "inertial": {"solver.frame": "inertial"}}


def main() -> None:
    print("| case | frame | accepted | rejected | rhs calls | wall [s] | max F_n [N] |")
    print("|---|---|---|---|---|---|---|")
    for name, (preset, over) in CASES.items():
        base = load_preset(preset).with_overrides(over)
        simulate(base.with_overrides({"stop.t_end_s": 0.01}))  # warm the kernels
        for frame, fo in FRAMES.items():
            cfg = base.with_overrides(fo)
            best, res = float("inf"), None
            for _ in range(2):
                t = time.perf_counter()
                res = simulate(cfg)
                best = min(best, time.perf_counter() - t)
            s = res.summary
            print(f"| {name} | {frame} | {s['n_steps_accepted']} | {s['n_steps_rejected']} | "
                  f"{s['n_rhs_evaluations']} | {best:.3f} | {s['max_normal_force_N']:.1f} |")


if __name__ == "__main__":
    main()
