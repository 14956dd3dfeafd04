"""The runs of ``benchmarks/touchdown.py``, this checkout beside a baseline checkout, in one run
(prints a table). Each round runs every case in a fresh process for each checkout, the two
alternating; a case's time is the best over its repeats and the rounds.

Run:  taskset -c 0 .venv/bin/python benchmarks/compare.py --baseline /path/to/other/src
          [--rounds 3]

Make a baseline with ``git worktree add /tmp/baseline REV``; its first round also compiles
its kernels (not timed: each process warms its kernels before timing).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

# One process of one checkout: warm the kernels, then best-of-n timings of each case.
WORKER = r"""
import json, time
import numpy as np
from rotordrop import load_preset, simulate

def best(fn, repeat):
    b = np.inf
    for _ in range(repeat):
        t = time.perf_counter(); fn(); b = min(b, time.perf_counter() - t)
    return b

a = load_preset("sun2021")
fwd = a.with_overrides({"auxiliary_bearing.friction_torque_coefficient": 0.1})
bwd = a.with_overrides({"auxiliary_bearing.friction_torque_coefficient": 2.0})
b = load_preset("sun2021_b")
simulate(fwd.with_overrides({"stop.t_end_s": 0.01}))
simulate(b.with_overrides({"stop.t_end_s": 0.01}))
win = fwd.with_overrides({"stop.t_end_s": 0.05})
rows = {
    "model A, 20 s at c_Tf = 0.1": best(lambda: simulate(fwd), 3),
    "model A, c_Tf = 2 to its stop": best(lambda: simulate(bwd), 3),
    "model A, 50 ms window (simulate)": best(lambda: simulate(win), 5),
    "model A, 50 ms window (kernel only)":
        min(simulate(win).stats["integration_wall_time_s"] for _ in range(5)),
    "model B, sun2021_b 20 s, dry-whip rule": best(lambda: simulate(
        b.with_overrides({"stop.backward_whirl_rule": "dry_whip"})), 3),
    "model B, sun2021_b, c_Tf = 2 to its stop": best(lambda: simulate(
        b.with_overrides({"auxiliary_bearing.friction_torque_coefficient": 2.0})), 3),
    "model B on sun2021 (one AB), 20 s": best(lambda: simulate(
        fwd.with_overrides({"model": "B"})), 3),
}
print(json.dumps(rows))
"""


def _run(src: str) -> dict[str, float]:
    env = dict(os.environ, PYTHONPATH=src)
    out = subprocess.run([sys.executable, "-c", WORKER], env=env, check=True,
                         capture_output=True, text=True).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--baseline", required=True, help="src folder of the checkout to compare")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    here = str(Path(__file__).resolve().parents[1] / "src")
    best: dict[str, dict[str, float]] = {"this": {}, "baseline": {}}
    for _ in range(args.rounds):
        for name, src in (("baseline", args.baseline), ("this", here)):
            for case, t in _run(src).items():
                best[name][case] = min(best[name].get(case, float("inf")), t)
    print("| run | baseline [s] | this checkout [s] | ratio |\n|---|---|---|---|")
    for case, t0 in best["baseline"].items():
        t1 = best["this"][case]
        print(f"| {case} | {t0:.4f} | {t1:.4f} | {t1 / t0:.3f} |")


if __name__ == "__main__":
    main()
