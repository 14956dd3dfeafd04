"""The paper's 40-point c_Tf sweep (0.1-2), end to end, serially and on the local pool.

Run on the 2-core development machine: .venv/bin/python benchmarks/sweep.py
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

from rotordrop import load_preset
from rotordrop.sweep import SweepSpec, sweep
from rotordrop.sweep.engine import default_workers


def main() -> None:
    cfg = load_preset("sun2021")
    spec = SweepSpec(grid={"auxiliary_bearing.friction_torque_coefficient": "0.1:2:40"})
    workers = min(2, default_workers())
    rows = []
    for write_runs, tag in ((True, "run file per case"), (False, "summaries only")):
        with tempfile.TemporaryDirectory() as tmp:
            t = time.perf_counter()
            ser = sweep(cfg, spec, "serial", out_dir=Path(tmp) / "serial", write_runs=write_runs)
            t_serial = time.perf_counter() - t
            t = time.perf_counter()
            par = sweep(cfg, spec, "local", workers=workers, out_dir=Path(tmp) / "pool",
                        write_runs=write_runs)
            t_pool = time.perf_counter() - t
            size = sum(p.stat().st_size for p in (Path(tmp) / "pool").rglob("*")) / 1e6
        assert len(ser.table) == len(par.table) == 40
        counts = par.table["whirl_direction"].value_counts().to_dict()
        rows += [
            (f"[{tag}]", "", ""),
            ("  outcomes", ", ".join(f"{k} {v}" for k, v in sorted(counts.items())), ""),
            ("  serial, end to end [s]", f"{t_serial:.2f}", ""),
            (f"  local pool, {workers} workers, end to end [s]", f"{t_pool:.2f}", "<= 30 (aim 15)"),
            ("  parallel efficiency T_serial / (workers T_pool)",
             f"{t_serial / (workers * t_pool):.1%}", ">= 85 %"),
            ("  longest case [s]", f"{par.table['case_wall_time_s'].max():.2f}", ""),
            ("  study folder [MB]", f"{size:.0f}", ""),
        ]
    print(f"{'quantity':48s} {'value':>28s}   target")
    for name, val, tgt in rows:
        print(f"{name:48s} {val:>28s}   {tgt}")


if __name__ == "__main__":
    main()
