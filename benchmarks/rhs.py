"""The cost of one right-hand-side evaluation of each touchdown model, in contact, for this
checkout beside a baseline checkout (prints a table; best of the repeats, fresh processes).

Run:  taskset -c 0 .venv/bin/python benchmarks/rhs.py --baseline /path/to/other/src

A checkout from before the model registry (87e724d) keeps model A's right-hand side in
``rotordrop.touchdown.rhs``; both layouts are found.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

WORKER = r"""
import json, time
import numpy as np
from numba import njit
import rotordrop as rd
from rotordrop.touchdown.pack import initial_state, pack_parameters
try:
    from rotordrop.models.rigid_3dof.rhs import evaluate
    from rotordrop.models.rigid_5dof.rhs import evaluate_b
    from rotordrop.models.common import layout as L
except ImportError:  # before the model registry
    from rotordrop.touchdown.rhs import evaluate
    from rotordrop.touchdown.rhs_b import evaluate_b
    from rotordrop.touchdown import layout as L

@njit
def loop(f, n, y, mode, p, dy, o, work):
    s = 0.0
    for _ in range(n):
        y[0] += 1e-15
        f(0.0, y, mode, p, dy, o, work)
        s += dy[3]
    return s

def best(f, cfg, y_set, mode_set, n=200_000, repeat=5):
    p = pack_parameters(cfg)
    y = initial_state(cfg)
    for i, v in y_set.items():
        y[i] = v
    mode = np.array(mode_set, dtype=np.int64)
    dy, o, work = np.zeros_like(y), np.zeros(L.N_OBS), np.zeros(L.N_WORK)
    loop(f, 10, y, mode, p, dy, o, work)
    b = np.inf
    for _ in range(repeat):
        t = time.perf_counter(); loop(f, n, y, mode, p, dy, o, work)
        b = min(b, time.perf_counter() - t)
    return b / n * 1e9

a = rd.load_preset("sun2021").with_overrides({"auxiliary_bearing.friction_torque_coefficient": 2.0})
def gaps(cfg):  # (radial clearance, axial gap) of the first station, in either schema
    if hasattr(cfg, "machine"):
        return cfg.machine.stations[0].radial_clearance_m, cfg.machine.axial.gap_m
    return cfg.geometry.radial_clearance_m, cfg.geometry.axial_gap_m

c, g = gaps(a)
# Model A on the AB and on the end face, ring stuck: radial, face and ring friction all active.
rows = {"model A, radial + end-face contact": best(
    evaluate, a, {0: c + 2e-5, 1: 1e-6, 3: 0.01, 4: -0.3, 2: -g - 1e-6}, [1, 1, 1, 1, 0, 1])}
b = rd.load_preset("sun2021_b")
cb = gaps(b)[0]
# Model B translated into both ABs.
rows["model B, contact at both ABs"] = best(
    evaluate_b, b, {0: cb + 2e-5, 4: 0.01, 8: -g - 1e-6}, [1, 1, 1, 1, 1, 1, 0, 0, 1])
print(json.dumps(rows))
"""


def run(src: str) -> dict[str, float]:
    env = {**os.environ, "PYTHONPATH": src}
    out = subprocess.run([sys.executable, "-c", WORKER], env=env, capture_output=True, text=True,
                         check=True, cwd=str(Path(src).parent))
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="the other checkout's src folder")
    ap.add_argument("--rounds", type=int, default=2)
    args = ap.parse_args()
    here = str(Path(__file__).resolve().parents[1] / "src")
    base: dict[str, float] = {}
    this: dict[str, float] = {}
    for _ in range(args.rounds):  # alternating, best of the rounds
        for src, acc in ((args.baseline, base), (here, this)):
            for k, v in run(src).items():
                acc[k] = min(acc.get(k, float("inf")), v)
    print("| evaluation | baseline [ns] | this checkout [ns] | ratio |")
    print("|---|---|---|---|")
    for k in this:
        print(f"| {k} | {base[k]:.0f} | {this[k]:.0f} | {this[k] / base[k]:.3f} |")


if __name__ == "__main__":
    main()
