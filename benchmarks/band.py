"""Monte Carlo throughput on the calibrated band, this checkout beside a baseline checkout, in
one run (prints a table): drops per core-second, and the 10 000-drop study projected from it.

The study is the paper's band on the calibrated preset: c_Tf uniform in 0.3-0.55 and the
unbalance phase uniform in 0-2π, summaries only (no run files). Its drops have their natural
lengths: a backward whirl stops at the 0.5 s check, a forward one runs its 20 s. Each
checkout runs the same cases (the study's seeded draws) serially in a fresh process pinned to
one core, the two alternating over the rounds; a checkout's time is its best round. This
checkout then runs the same study on the local pool, one worker per core, for the projection.

Run:  .venv/bin/python benchmarks/band.py --baseline /path/to/other/src [--drops 24] [--rounds 2]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

WORKER = r"""
import json, sys, tempfile, time
import rotordrop as rd
from rotordrop.sweep import SweepSpec, sweep
n, executor, workers = int(sys.argv[1]), sys.argv[2], int(sys.argv[3])
cfg = rd.load_preset("sun2021_calibrated")
rd.simulate(cfg.with_overrides({"stop.t_end_s": 0.01}))  # warm the kernels (not timed)
spec = SweepSpec(random={"auxiliary_bearing.friction_torque_coefficient": "uniform:0.3:0.55",
                         "machine.rotor.unbalance_phase_rad": "uniform:0:6.283185307179586"},
                 n_samples=n, seed=2021)
with tempfile.TemporaryDirectory() as tmp:
    t = time.perf_counter()
    res = sweep(cfg, spec, executor, workers=workers or None, out_dir=tmp, write_runs=False)
    wall = time.perf_counter() - t
tab = res.table
print(json.dumps({"wall": wall, "n": int(len(tab)),
                  "backward": int((tab["whirl_direction"] == "backward").sum()),
                  "simulated_s": float(tab["t_reached_s"].sum()) if "t_reached_s" in tab else None}))
"""


def _run(src: str, n: int, executor: str, workers: int, cores: str) -> dict:
    env = dict(os.environ, PYTHONPATH=src)
    out = subprocess.run(["taskset", "-c", cores, sys.executable, "-c", WORKER, str(n), executor,
                          str(workers)], env=env, check=True, capture_output=True, text=True,
                         cwd=str(Path(src).parent)).stdout
    return json.loads(out.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="the other checkout's src folder")
    ap.add_argument("--drops", type=int, default=24)
    ap.add_argument("--rounds", type=int, default=2)
    args = ap.parse_args()
    here = str(Path(__file__).resolve().parents[1] / "src")
    best: dict[str, dict] = {}
    for _ in range(args.rounds):
        for tag, src in (("baseline", args.baseline), ("this checkout", here)):
            r = _run(src, args.drops, "serial", 0, "0")
            if tag not in best or r["wall"] < best[tag]["wall"]:
                best[tag] = r
    n_cores = min(2, os.cpu_count() or 1)
    pool = _run(here, args.drops, "local", n_cores, ",".join(map(str, range(n_cores))))
    rate = {k: v["n"] / v["wall"] for k, v in best.items()}
    print(f"{args.drops} drops of the calibrated band (c_Tf 0.3-0.55, phase 0-2π), summaries only")
    print("| | baseline | this checkout | ratio |")
    print("|---|---|---|---|")
    b, t = best["baseline"], best["this checkout"]
    print(f"| serial, one core [s] | {b['wall']:.2f} | {t['wall']:.2f} | {t['wall'] / b['wall']:.3f} |")
    print(f"| drops per core-second | {rate['baseline']:.3f} | {rate['this checkout']:.3f} | "
          f"{rate['this checkout'] / rate['baseline']:.2f}x |")
    print(f"| backward / drops | {b['backward']}/{b['n']} | {t['backward']}/{t['n']} | |")
    eff = (t["wall"] / n_cores) / pool["wall"]
    print(f"| local pool, {n_cores} workers [s] | | {pool['wall']:.2f} | efficiency {eff:.0%} |")
    for tag in ("baseline", "this checkout"):
        ideal = 10_000 / (rate[tag] * n_cores) / 60.0
        print(f"| 10 000 drops on {n_cores} cores, projected [min] ({tag}) | | {ideal:.1f} at "
              f"full use of the cores, {ideal / eff:.1f} at this checkout's pool efficiency | |")
    # A few long drops among many short ones leave a small study's pool idle at its end (and
    # its start-up is a second): a study of 10 000 drops keeps both workers busy.


if __name__ == "__main__":
    main()
