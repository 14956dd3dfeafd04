"""``make demo``: the paper's main case, end to end.

Prints the preset bearing's load-deflection table, runs ``sun2021`` at c_Tf = 0.1 for 20 s
and at c_Tf = 2 until its stop (backward whirl at 0.5 s), and writes to ``demo-output/``: both
run files, the figures of each run, the c_Tf comparison figures and one HTML report.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import numpy as np

from . import load_preset, save_result, simulate
from .analysis.plots import PLOT_KINDS, plot_max_force_by, plot_whirl_by
from .analysis.report import write_report
from .cli.bearing import bearing_table


def _save(ax, path: Path) -> Path:
    import matplotlib.pyplot as plt

    ax.figure.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(ax.figure)
    return path


def main(out_dir: str = "demo-output") -> int:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    cfg = load_preset("sun2021")
    table = bearing_table(cfg.machine.stations[0].bearing, 5000 * np.pi / 30,
                          np.linspace(0, 0.3e-3, 7), np.linspace(0, 0.1e-3, 5))
    print("Preset bearing (duplex DB pair), radial load-deflection:")
    for r in table["radial"]:
        print(f"  delta_r = {r['delta_r_m'] * 1e3:6.3f} mm   F_n = {r['Fr_N'] / 1e3:9.3f} kN   "
              f"alpha' = {r['contact_angle_deg']:6.2f} deg   T = {r['torque_Nm']:7.3f} N m")
    (out / "bearing.json").write_text(json.dumps(table, indent=2) + "\n")
    written = [out / "bearing.json"]
    results = []
    for ctf in (0.1, 2.0):
        tag = f"ctf{ctf:g}"
        res = simulate(cfg.with_overrides({"auxiliary_bearing.friction_torque_coefficient": ctf}),
                       progress=True)
        results.append(res)
        s = res.summary
        print(f"\nc_Tf = {ctf:g}: {s['termination']} at {s['t_end_s']:.2f} s, whirl "
              f"{s['whirl_direction']}, T_t = {s['transition_time_s']:.3f} s, "
              f"max F_n = {s['max_normal_force_N'] / 1e3:.1f} kN "
              f"({s['max_normal_force_over_C']:.2f} C), "
              f"max delta_r = {s['max_radial_deflection_m'] * 1e3:.3f} mm, "
              f"wall = {s['wall_time_s']:.2f} s")
        written.append(save_result(res, out / f"run_{tag}.nc", command="make demo"))
        for kind, fn in PLOT_KINDS.items():
            written.append(_save(fn(res), out / f"{kind}_{tag}.png"))
    written.append(_save(plot_whirl_by(results), out / "whirl_vs_ctf.png"))
    written.append(_save(plot_max_force_by(results), out / "max_force_vs_ctf.png"))
    written.append(write_report(results, out / "report.html"))
    print("\nwritten:")
    for p in written:
        print("  ", p)
    print(f"\nopen {out / 'report.html'} in a browser for the drop report")
    return 0


if __name__ == "__main__":
    sys.exit(main(*sys.argv[1:]))
