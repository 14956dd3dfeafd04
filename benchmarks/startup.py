"""Start-up time of the light CLI commands, this checkout beside a baseline checkout, in one run
(prints a table: the median of several fresh processes per command).

Run:  .venv/bin/python benchmarks/startup.py [--baseline /path/to/other/checkout/src] [--repeat 7]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COMMANDS = (
    ["--help"],
    ["params", "list"],
    ["params", "show", "sun2021"],
    ["params", "validate", str(ROOT / "examples" / "sun2021_ctf0.4.toml")],
    ["simulate", "--help"],
)


def time_command(cmd: list[str], src: str, **env_extra: str) -> float:
    """Wall seconds of ``python -m rotordrop CMD`` in a fresh process importing rotordrop from
    ``src`` (with ``env_extra`` in its environment)."""
    env = {**os.environ, "PYTHONPATH": src, **env_extra}
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "rotordrop", *cmd], env=env, capture_output=True,
                   check=True)
    return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--baseline", default=None, help="src folder of the checkout to compare")
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    builds = [("this checkout", str(ROOT / "src"))]
    if args.baseline:
        builds.append(("baseline", args.baseline))
    print(f"{'command':<48}" + "".join(f"{label:>16}" for label, _ in builds))
    for cmd in COMMANDS:
        cells = []
        for _, src in builds:
            time_command(cmd, src)  # warm the file cache
            # Alternating would be fairer across builds; fresh processes keep them independent.
            cells.append(statistics.median(time_command(cmd, src) for _ in range(args.repeat)))
        shown = " ".join(c if "/" not in c else Path(c).name for c in cmd)
        print(f"rotordrop {shown:<38}" + "".join(f"{c:>14.2f} s" for c in cells))


if __name__ == "__main__":
    main()
