"""The first run after an install: a fresh process with an empty numba cache (import, compile,
a 0.5 s drop, its run file), against the same after ``rotordrop warm-cache`` (what make's
install step does), and the warming itself; with ``--baseline``, the other checkout's first
run beside (it warms nothing at install, so its first run compiles). Each build gets its own
empty cache (NUMBA_CACHE_DIR).

Run:  taskset -c 0 .venv/bin/python benchmarks/first_run.py [--baseline OTHER/src]
      [--preset sun2021_b --model rigid_5dof]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from startup import time_command

ROOT = Path(__file__).resolve().parents[1]


def _time(args: list[str], src: str, cache: str) -> float:
    return time_command(args, src, NUMBA_CACHE_DIR=cache)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", default=None, help="src folder of the checkout to compare")
    ap.add_argument("--preset", default="sun2021")
    ap.add_argument("--model", default="rigid_3dof", help="the preset's model (to warm)")
    args = ap.parse_args()
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        run = ["simulate", "--preset", args.preset, "--t-end", "0.5", "--quiet", "-o",
               str(Path(tmp) / "run.nc")]
        this = str(ROOT / "src")
        rows.append(("this checkout, first run, cache empty", _time(run, this, f"{tmp}/a")))
        rows.append(("this checkout, warm-cache (the install step)",
                     _time(["warm-cache", "--model", args.model], this, f"{tmp}/b")))
        rows.append(("this checkout, first run after warm-cache", _time(run, this, f"{tmp}/b")))
        if args.baseline:
            rows.append(("baseline, first run after install (cache empty)",
                         _time(run, args.baseline, f"{tmp}/c")))
    print(f"first run: `rotordrop simulate --preset {args.preset} --t-end 0.5 -o run.nc` in a "
          "fresh process")
    print(f"{'':52s} {'wall [s]':>9s}")
    for name, t in rows:
        print(f"{name:52s} {t:9.1f}")


if __name__ == "__main__":
    main()
