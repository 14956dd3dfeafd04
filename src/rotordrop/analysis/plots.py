"""Figures of one touchdown and of a set of runs (the paper's Figs 3–7).

Each function draws on ``ax`` (a new figure when None) and returns the Axes; none calls
``plt.show()``. Quantities come from the run dataset and the metrics of :mod:`.metrics`, so
a figure and the summary can never disagree.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..touchdown.whirl import filter_length_s
from .metrics import ensure_metrics
from .table import study_frame
from .whirl import filtered_whirl_speed


def _axes(ax, figsize=(7.0, 3.6)):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=figsize, layout="constrained")
    return ax


def shade_out_of_validity(ax, ds) -> None:
    """Shade the intervals in which a bearing model is out of its range (``valid`` = 0)."""
    t = ds["time"].values
    for name in ("valid", "valid_lower"):
        if name not in ds or t.size == 0:
            continue
        bad = ds[name].values == 0
        if not bad.any():
            continue
        edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(np.int8), [0]])))
        for i, (a, b) in enumerate(zip(edges[::2], edges[1::2], strict=True)):
            ax.axvspan(t[a], t[min(b, t.size - 1)], color="C3", alpha=0.12, lw=0,
                       label="outside the bearing model's range" if i == 0 and name == "valid"
                       else None)


def _label(result) -> str:
    ensure_metrics(result)
    c = result.config.auxiliary_bearing.friction_torque_coefficient
    return f"{result.config.parameter_set}, c_Tf = {c:g}"


def _window(ds, window):
    if window is None:
        return ds
    return ds.sel(time=slice(float(window[0]), float(window[1])))


def _per_ctf(df, how: dict[str, str]):
    """One value per c_Tf (a random study has many drops per c_Tf): mean, min or max."""
    return df.groupby("c_Tf", sort=True).agg({k: v for k, v in how.items() if k in df})


def plot_orbit(result, ax=None, window: Sequence[float] | None = None,
               windows: Sequence[Sequence[float]] | None = None):
    """AB-plane orbit in mm with the clearance circle (paper Fig 4).

    Default: the first 0.05 s after the drop and the last 0.05 s of the run.
    """
    ax = _axes(ax, figsize=(5.0, 5.0))
    ds = result.dataset
    t_end = float(ds.time[-1])
    if window is not None:
        windows = [window]
    if windows is None:
        windows = [(0.0, min(0.05, t_end)), (max(t_end - 0.05, 0.0), t_end)]
    two = "x_lower" in ds
    for a, b in windows:
        part = _window(ds, (a, b))
        ax.plot(part.x * 1e3, part.y * 1e3, lw=0.6, label=f"{'upper AB, ' if two else ''}{a:g}–{b:g} s")
        if two:
            ax.plot(part.x_lower * 1e3, part.y_lower * 1e3, lw=0.6, ls="--",
                    label=f"lower AB, {a:g}–{b:g} s")
    c = result.config.geometry.radial_clearance_m * 1e3
    th = np.linspace(0.0, 2.0 * np.pi, 361)
    ax.plot(c * np.cos(th), c * np.sin(th), "k--", lw=1.0, label=f"clearance c = {c:.3g} mm")
    r = max(c * 1.3, float(np.max(np.hypot(ds.x, ds.y))) * 1e3 * 1.05)
    ax.set(xlim=(-r, r), ylim=(-r, r), aspect="equal", xlabel="x [mm]", ylabel="y [mm]",
           title=f"orbit ({_label(result)})")
    ax.legend(fontsize=7, loc="upper right")
    return ax


def plot_normal_force(result, ax=None, window: Sequence[float] | None = None, rated: bool = True):
    """Normal force against time, log scale, with C and C0 and the force windows (paper Fig 5)."""
    ax = _axes(ax)
    ds = _window(result.dataset, window)
    two = "normal_force_lower_peak" in ds
    ax.semilogy(ds.time, np.maximum(ds.normal_force_peak, 1.0), lw=0.6,
                label="F_n, upper AB (peak per sample)" if two else "F_n (peak per sample)")
    if two:
        ax.semilogy(ds.time, np.maximum(ds.normal_force_lower_peak, 1.0), lw=0.6, alpha=0.8,
                    label="F_n, lower AB")
    if rated:
        ab = result.config.auxiliary_bearing
        ax.axhline(ab.rated_dynamic_load_N, color="C3", ls="--", lw=1.0,
                   label=f"C = {ab.rated_dynamic_load_N / 1e3:.1f} kN")
        ax.axhline(ab.rated_static_load_N, color="C1", ls=":", lw=1.0,
                   label=f"C0 = {ab.rated_static_load_N / 1e3:.1f} kN")
    for a, _ in result.config.analysis.force_windows_s[1:]:
        if a < float(ds.time[-1]):
            ax.axvline(a, color="0.6", lw=0.6)
    shade_out_of_validity(ax, ds)
    ax.set(xlabel="time [s]", ylabel="normal force [N]", title=f"normal force ({_label(result)})")
    ax.legend(fontsize=7)
    return ax


def plot_axial(result, ax=None, window: Sequence[float] | None = None):
    """Axial position z in mm against time, with the end face of the inner ring (paper Fig 7)."""
    ensure_metrics(result)
    ax = _axes(ax)
    ds = _window(result.dataset, window if window is not None else (0.0, 0.05))
    ax.plot(ds.time, ds.z * 1e3, lw=0.8, label="z")
    g = result.config.geometry.axial_gap_m * 1e3
    ax.axhline(-g, color="k", ls="--", lw=1.0, label=f"end face, z = −{g:.3g} mm")
    shade_out_of_validity(ax, ds)
    s = result.summary
    ax.set(xlabel="time [s]", ylabel="axial position [mm]",
           title=f"axial motion ({_label(result)}): {s.get('n_axial_bounces', '?')} bounces, "
           f"steady z = {s.get('steady_axial_position_m', np.nan) * 1e3:.3f} mm")
    ax.legend(fontsize=7)
    return ax


def plot_whirl(result, ax=None, window: Sequence[float] | None = None):
    """Filtered whirl speed, spin speed and inner-ring speed against time, T_t marked."""
    ensure_metrics(result)
    ax = _axes(ax)
    ds = result.dataset
    w = filtered_whirl_speed(ds.time.values, ds.whirl_angle.values, filter_length_s(result.config))
    sel = np.ones(ds.time.size, dtype=bool)
    if window is not None:
        sel = (ds.time.values >= window[0]) & (ds.time.values <= window[1])
    t = ds.time.values[sel]
    ax.plot(t, w[sel], lw=0.8, label="whirl speed (1 spin period average)")
    ax.plot(t, ds.spin_speed.values[sel], lw=0.8, ls="--", label="spin speed Ω")
    ax.plot(t, ds.inner_ring_speed.values[sel], lw=0.8, ls=":", label="inner-ring speed β̇")
    shade_out_of_validity(ax, ds.isel(time=np.flatnonzero(sel)))
    tt = result.summary.get("transition_time_s", np.nan)
    if np.isfinite(tt):
        ax.axvline(tt, color="C3", lw=0.8, label=f"T_t = {tt:.3f} s")
    ax.set(xlabel="time [s]", ylabel="speed [rad/s]",
           title=f"whirl: {result.summary.get('whirl_direction', '?')} ({_label(result)})")
    ax.legend(fontsize=7)
    return ax


def plot_whirl_vs_ctf(runs: Any, ax=None):
    """Whirl speed All and Steady against c_Tf, marked by direction (paper Fig 3).

    ``runs``: a sequence of Results or a study table (one row per run, see ``study_frame``).
    """
    ax = _axes(ax)
    df = study_frame(runs).sort_values("c_Tf")
    agg = _per_ctf(df, {"whirl_speed_all_mean_rad_s": "mean", "whirl_speed_all_min_rad_s": "min",
                        "whirl_speed_all_max_rad_s": "max", "whirl_speed_steady_mean_rad_s": "mean"})
    ax.plot(agg.index, agg["whirl_speed_all_mean_rad_s"], "o-", ms=4, lw=0.8, label="All (mean)")
    ax.fill_between(agg.index, agg["whirl_speed_all_min_rad_s"], agg["whirl_speed_all_max_rad_s"],
                    alpha=0.15, label="All (min–max)")
    ax.plot(agg.index, agg["whirl_speed_steady_mean_rad_s"], "s--", ms=4, lw=0.8,
            label="Steady (mean)")
    markers = {"forward": "^", "backward": "v", "irregular": "x", "no_contact": "."}
    for d, m in markers.items():
        part = df[df["whirl_direction"] == d]
        if len(part):
            ax.scatter(part["c_Tf"], part["whirl_speed_final_rad_s"], marker=m, s=30, zorder=3,
                       label=f"final, {d}")
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set(xlabel="friction torque coefficient c_Tf", ylabel="whirl speed [rad/s]",
           title="whirl speed against c_Tf")
    ax.legend(fontsize=7)
    return ax


def plot_max_force_vs_ctf(runs: Any, ax=None):
    """Windowed maximum normal force against c_Tf with the rated dynamic load (paper Fig 6)."""
    ax = _axes(ax)
    df = study_frame(runs).sort_values("c_Tf")
    cols = sorted(c for c in df.columns if c.startswith("max_normal_force_by_window_N["))
    windows = df.attrs.get("force_windows_s", [])
    agg = _per_ctf(df, {c: "max" for c in cols})
    for i, col in enumerate(cols):
        lab = f"{windows[i][0]:g}–{windows[i][1]:g} s" if i < len(windows) else col
        ax.semilogy(agg.index, agg[col], "o-", ms=4, lw=0.8, label=lab)
    if "rated_dynamic_load_N" in df:
        C = float(df["rated_dynamic_load_N"].iloc[0])
        ax.axhline(C, color="C3", ls="--", lw=1.0, label=f"C = {C / 1e3:.1f} kN")
    ax.set(xlabel="friction torque coefficient c_Tf", ylabel="max normal force [N]",
           title="maximum normal force by window against c_Tf")
    ax.legend(fontsize=7)
    return ax


def plot_backward_probability(table: Any, ax=None, confidence: float = 0.95):
    """Probability of backward whirl against c_Tf with exact binomial intervals (random study)."""
    from ..sweep.stats import backward_probability

    ax = _axes(ax)
    df = study_frame(table)
    p = backward_probability(df, by="c_Tf", confidence=confidence)
    yerr = np.vstack([p["p_backward"] - p["ci_low"], p["ci_high"] - p["p_backward"]])
    ax.errorbar(p["c_Tf"], p["p_backward"], yerr=yerr, fmt="o-", ms=4, lw=0.8, capsize=3,
                label=f"P(backward), {confidence:.0%} Clopper–Pearson")
    ax.set(xlabel="friction torque coefficient c_Tf", ylabel="probability of backward whirl",
           ylim=(-0.03, 1.03), title=f"backward whirl probability ({int(p['n'].sum())} valid drops)")
    ax.legend(fontsize=7)
    return ax


def plot_force_distribution(table: Any, ax=None, window: int = 0):
    """Distribution of a window's maximum normal force per c_Tf (box plot), with C."""
    ax = _axes(ax)
    df = study_frame(table)
    col = f"max_normal_force_by_window_N[{window}]"
    groups = [(c, g[col].dropna().values) for c, g in df.groupby("c_Tf", sort=True)]
    groups = [(c, v) for c, v in groups if v.size]
    pos = [c for c, _ in groups]
    width = 0.6 * (min(np.diff(pos)) if len(pos) > 1 else 0.1)
    ax.boxplot([v for _, v in groups], positions=pos, widths=width, manage_ticks=False)
    ax.set_yscale("log")
    if "rated_dynamic_load_N" in df and len(df):
        C = float(df["rated_dynamic_load_N"].dropna().iloc[0])
        ax.axhline(C, color="C3", ls="--", lw=1.0, label=f"C = {C / 1e3:.1f} kN")
        ax.legend(fontsize=7)
    wins = df.attrs.get("force_windows_s", [])
    lab = f"{wins[window][0]:g}–{wins[window][1]:g} s" if window < len(wins) else f"window {window}"
    ax.set(xlabel="friction torque coefficient c_Tf", ylabel="max normal force [N]",
           title=f"maximum normal force in {lab}, distribution over drops")
    return ax


PLOT_KINDS = {
    "orbit": plot_orbit,
    "normal-force": plot_normal_force,
    "axial": plot_axial,
    "whirl": plot_whirl,
}
