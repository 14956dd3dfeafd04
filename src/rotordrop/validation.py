"""The paper's claims as checks on a c_Tf sweep and a Monte Carlo in the critical band.

Sun et al. (2021) state six results (model.md V17). Each is turned here into a test with the
tolerance the paper's wording supports; ``make validate`` runs the full study on the calibrated
preset and prints the claim table, ``tests/validation`` asserts it, and a reduced study runs
in ``make test``. The criteria are rotordrop's reading of the paper's words, stated in each
claim's ``criterion`` so that a reviewer can disagree with them explicitly.
"""

from __future__ import annotations

import json
import sys
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .analysis.stats import CTF, backward_probability
from .config import Config
from .sweep import SweepSpec, sweep

C_FORWARD_BELOW = 0.35  # paper: forward for c_Tf < 0.35
C_BACKWARD_ABOVE = 0.5  # paper: backward for c_Tf > 0.5
C_CROSSING = 0.325  # paper: the first-window maximum crosses C near here
STEADY_FORCE_N = 1000.0  # paper: the force falls to the centrifugal level, "a few hundred N to ≈ 1 kN"


@dataclass
class Claim:
    number: str
    statement: str
    criterion: str
    measured: str
    passed: bool


def grid_values(n: int = 28) -> list[float]:
    """c_Tf from 0.1 to 2 with at least ``n`` points, half of them in the band 0.3-0.55."""
    dense = np.round(np.linspace(0.3, 0.55, max(n // 2, 6)), 4)
    coarse = np.round(np.concatenate([np.linspace(0.1, 0.3, 4)[:-1],
                                      np.linspace(0.55, 2.0, max(n - len(dense) - 3, 4))[1:]]), 4)
    return sorted({float(v) for v in np.concatenate([coarse, dense])})


def run_study(cfg: Config, *, n_grid: int = 28, band: tuple[float, ...] = (0.3, 0.35, 0.4, 0.45, 0.5, 0.55),
              n_mc: int = 50, seed: int = 2021, workers: int | None = None,
              out_dir: str | Path | None = None, t_end_s: float | None = None,
              progress: bool = False) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The c_Tf sweep and the Monte Carlo in the band; each drop perturbs the touchdown state
    (unbalance ±0.5 % sd, a 5 µm sd initial offset and a 1 mm/s sd lateral velocity)."""
    if t_end_s is not None:
        cfg = cfg.with_overrides({"stop.t_end_s": t_end_s})
    out = Path(out_dir) if out_dir is not None else None
    grid = sweep(cfg, SweepSpec(grid={CTF: grid_values(n_grid)}), workers=workers,
                 out_dir=out / "grid" if out else None, write_runs=False, progress=progress,
                 resume=bool(out and (out / "grid" / "sweep.json").exists()))
    U = cfg.machine.rotor.unbalance_kg_m
    # The band, plus the paper's two extreme cases (claim 6 compares them as ensembles).
    mc_spec = SweepSpec(grid={CTF: [0.1, *band, 2.0]}, n_samples=n_mc, seed=seed, random={
        "rotor.unbalance_kg_m": f"normal:{U}:{0.005 * U}",
        "initial_state.x_m": "normal:0:5e-6",
        "initial_state.vy_m_s": "normal:0:1e-3",
    })
    mc = sweep(cfg, mc_spec, workers=workers, out_dir=out / "band_mc" if out else None,
               write_runs=False, progress=progress,
               resume=bool(out and (out / "band_mc" / "sweep.json").exists()))
    return grid.table, mc.table


def _row(df: pd.DataFrame, ctf: float) -> pd.Series:
    return df.iloc[int(np.argmin(np.abs(df[CTF].values - ctf)))]


def evaluate_claims(grid: pd.DataFrame, mc: pd.DataFrame) -> list[Claim]:
    g = grid[grid["status"] == "ok"].sort_values(CTF)
    claims = []

    # 1. Forward below 0.35, backward above 0.5, state-dependent in between.
    low = g[g[CTF] < C_FORWARD_BELOW]
    high = g[g[CTF] > C_BACKWARD_ABOVE]
    bad_low = low[low["whirl_direction"] != "forward"][CTF].tolist()
    bad_high = high[high["whirl_direction"] != "backward"][CTF].tolist()
    p = backward_probability(mc) if len(mc) else pd.DataFrame()
    band = mc[(mc[CTF] >= C_FORWARD_BELOW) & (mc[CTF] <= C_BACKWARD_ABOVE) & (mc["status"] == "ok")]
    mixed = [c for c, grp in band.groupby(CTF) if grp["whirl_direction"].nunique() > 1]
    p_text = ", ".join(f"{r[CTF]:g}: {r['p_backward']:.2f} [{r['ci_low']:.2f}, {r['ci_high']:.2f}]"
                       for _, r in p.iterrows()) if len(p) else "no Monte Carlo"
    claims.append(Claim(
        "1", "forward whirl for c_Tf < 0.35, backward for c_Tf > 0.5, state-dependent between",
        "every sweep point below 0.35 forward, every point above 0.5 backward; in the Monte Carlo "
        "at least one c_Tf in [0.35, 0.5] with more than one outcome",
        f"non-forward below 0.35: {bad_low or 'none'}; non-backward above 0.5: {bad_high or 'none'}; "
        f"mixed at c_Tf = {mixed or 'none'}; P(backward) per c_Tf: {p_text}",
        not bad_low and not bad_high and bool(mixed),
    ))

    # 2. Forward whirl speed independent of c_Tf; backward whirl speed grows with it.
    fw = g[g["whirl_direction"] == "forward"]
    bw = g[g["whirl_direction"] == "backward"]
    spread = float((fw["whirl_speed_steady_mean_rad_s"].max() - fw["whirl_speed_steady_mean_rad_s"].min())
                   / fw["whirl_speed_steady_mean_rad_s"].mean()) if len(fw) > 1 else float("nan")
    # The backward whirl speed at the paper's check time (mean over 0.45-0.5 s), where every
    # run has been, whether it stopped there or went on.
    bws = -bw["whirl_speed_at_check_rad_s"]
    rho = float(pd.Series(bw[CTF].values).corr(pd.Series(bws.values), method="spearman")) \
        if len(bw) > 2 else float("nan")
    claims.append(Claim(
        "2", "forward whirl speed roughly independent of c_Tf; backward whirl speed grows with c_Tf",
        "steady forward whirl speeds within 5 % of each other; Spearman correlation of c_Tf with "
        "the backward whirl speed |α̇| (mean over 0.45-0.5 s) ≥ 0.8",
        f"forward spread {spread:.1%} over {len(fw)} runs; backward ρ = {rho:.2f} over {len(bw)} runs "
        f"(α̇ over 0.45-0.5 s from {-bws.min():+.0f} to {-bws.max():+.0f} rad/s)"
        if len(bw) else "no backward run",
        bool(spread < 0.05 and rho >= 0.8),
    ))

    # 3. c_Tf = 2: F_n > 800 kN at 0.5 s and an AB deflection > 0.3 mm.
    r2 = _row(g, 2.0)
    t800 = float(r2["first_time_above_force_threshold_s"])
    f05 = float(r2["max_normal_force_by_window_N[0]"])
    d2 = float(r2["max_radial_deflection_m"])
    claims.append(Claim(
        "3", "c_Tf = 2: the normal force exceeds 800 kN at 0.5 s and the AB deflection 0.3 mm",
        "F_n passes 800 kN by 0.5 s, not far earlier (after 0.3 s); max δ_r > 0.3 mm",
        f"800 kN first at {t800:.3f} s; max F_n by 0.5 s {f05 / 1e3:.0f} kN; max δ_r {d2 * 1e3:.2f} mm",
        bool(np.isfinite(t800) and 0.3 <= t800 <= 0.5 and d2 > 0.3e-3),
    ))

    # 4. First-window maximum crosses C near 0.325; forward: max in the first window, then low.
    C = float(g["rated_dynamic_load_N"].iloc[0])
    above = g[g["max_normal_force_by_window_N[0]"] > C][CTF]
    crossing = float(above.min()) if len(above) else float("nan")
    below_after = g[(g[CTF] > crossing) & (g["max_normal_force_by_window_N[0]"] <= C)][CTF].tolist() \
        if np.isfinite(crossing) else []
    claims.append(Claim(
        "4a", "the 0-0.5 s maximum normal force crosses the rated dynamic load C near c_Tf ≈ 0.325",
        "the smallest c_Tf with a first-window maximum above C lies in [0.3, 0.375]",
        f"C = {C / 1e3:.1f} kN; first above C at c_Tf = {crossing:g}; "
        f"below C again at {below_after or 'none'}",
        bool(0.3 <= crossing <= 0.375),
    ))
    if len(fw):
        w0 = fw["max_normal_force_by_window_N[0]"]
        w_last = fw[[c for c in fw.columns if c.startswith("max_normal_force_by_window_N[")][-1]]
        first_is_max = bool((w0 >= fw[[c for c in fw.columns
                                       if c.startswith("max_normal_force_by_window_N[")]].max(axis=1)).all())
        steady = float(w_last.max())
        claims.append(Claim(
            "4b", "forward whirl: the maximum lies in the first window, then the force falls to the "
            "centrifugal level",
            f"for every forward run the first window holds the maximum and the last window's maximum "
            f"is ≤ {STEADY_FORCE_N / 1e3:g} kN",
            f"first window holds the maximum: {first_is_max}; last-window maximum up to "
            f"{steady / 1e3:.2f} kN ({steady / C:.1%} of C)",
            bool(first_is_max and steady <= STEADY_FORCE_N),
        ))

    # 5. Several rub-impacts within 0.05 s, nearly the same for all c_Tf.
    n_early = g["n_radial_contacts_early"]
    f_early = g["max_normal_force_early_N"]
    same = float((f_early.max() - f_early.min()) / f_early.mean())
    claims.append(Claim(
        "5", "several rub-impacts within 0.05 s of touchdown, with nearly the same orbit for all c_Tf",
        "at least 3 radial contacts in [0, 0.05) s for every c_Tf; their maximum force within 10 % "
        "across c_Tf",
        f"contacts in 0-0.05 s: {int(n_early.min())}-{int(n_early.max())}; early force spread {same:.1%}",
        bool(n_early.min() >= 3 and same <= 0.10),
    ))

    # 6. c_Tf = 2: fewer axial bounces and a slightly higher steady axial position than 0.1.
    # The bounce count is chaotic (one run says little), so the Monte Carlo means decide.
    def ensemble(ctf: float) -> pd.DataFrame:
        e = mc[(np.abs(mc[CTF] - ctf) < 1e-9) & (mc["status"] == "ok")] if len(mc) else mc
        return e if len(e) else g[np.abs(g[CTF] - ctf) < 1e-9]

    e01, e2 = ensemble(0.1), ensemble(2.0)
    n01 = float(e01["n_axial_contacts_by_window[0]"].mean())
    n2 = float(e2["n_axial_contacts_by_window[0]"].mean())
    z01 = float(e01["steady_axial_position_m"].mean())
    z2 = float(e2["steady_axial_position_m"].mean())
    claims.append(Claim(
        "6", "c_Tf = 2: fewer axial bounces and a slightly higher steady axial position than c_Tf = 0.1",
        "mean end-face contacts in 0-0.5 s (over the drops at each c_Tf) fewer at c_Tf = 2; its mean "
        "axial position at the end higher",
        f"contacts {n2:.1f} (2, {len(e2)} drops) vs {n01:.1f} (0.1, {len(e01)} drops); "
        f"z {z2 * 1e3:.3f} mm (2) vs {z01 * 1e3:.3f} mm (0.1)",
        bool(n2 < n01 and z2 > z01),
    ))
    return claims


def claim_table(claims: list[Claim]) -> str:
    lines = [f"{'#':3s} {'pass':5s} claim / measured"]
    for c in claims:
        lines.append(f"{c.number:3s} {'yes' if c.passed else 'NO':5s} {c.statement}")
        lines.append(f"{'':9s} measured: {c.measured}")
        lines.append(f"{'':9s} criterion: {c.criterion}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    import argparse

    from .presets import load_preset

    ap = argparse.ArgumentParser(prog="python -m rotordrop.validation",
                                 description="Run the paper-claim study and print the claim table.")
    ap.add_argument("--preset", default="sun2021_calibrated")
    ap.add_argument("--points", type=int, default=28)
    ap.add_argument("--samples", type=int, default=50)
    ap.add_argument("--workers", type=int, default=None)
    ap.add_argument("-o", "--output", default="validation-output")
    args = ap.parse_args(argv)
    cfg = load_preset(args.preset)
    out = Path(args.output)
    grid, mc = run_study(cfg, n_grid=args.points, n_mc=args.samples, workers=args.workers,
                         out_dir=out, progress=True)
    claims = evaluate_claims(grid, mc)
    text = claim_table(claims)
    print(f"\npreset {args.preset}: {len(grid)} sweep points, {len(mc)} Monte Carlo drops\n")
    print(text)
    (out / "claims.json").write_text(json.dumps([asdict(c) for c in claims], indent=2) + "\n")
    _figures(grid, mc, out)
    print(f"\nwritten: {out / 'claims.json'}, figures in {out}")
    return 0


def _figures(grid: pd.DataFrame, mc: pd.DataFrame, out: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .analysis.plots import (
        plot_backward_probability,
        plot_force_distribution,
        plot_max_force_by,
        plot_whirl_by,
    )

    for name, fn, df in (("fig3_whirl_vs_ctf", plot_whirl_by, grid),
                         ("fig6_max_force_vs_ctf", plot_max_force_by, grid),
                         ("band_backward_probability", plot_backward_probability, mc),
                         ("band_force_distribution", plot_force_distribution, mc)):
        ax = fn(df)
        ax.figure.savefig(out / f"{name}.png", dpi=110, bbox_inches="tight")
        plt.close(ax.figure)



if __name__ == "__main__":
    sys.exit(main())
