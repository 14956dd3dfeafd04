"""Figures of one touchdown and of a set of runs (the paper's Figs 3–7).

Each function draws on ``ax`` (a new figure when None) and returns the Axes; none calls
``plt.show()``. Quantities come from the run dataset and the metrics of ``analysis.metrics``, so
a figure and the summary can never disagree.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..config import force_windows, stations
from ..touchdown import output
from ..touchdown.output import blocks, n_samples, read
from ..touchdown.whirl import filter_length_s
from .metrics import ensure_metrics, sample_interval, whirl_speed_rows
from .stats import CTF
from .table import study_frame


def _axes(ax, figsize=(7.0, 3.6)):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=figsize, layout="constrained")
    return ax


# Points per curve on screen: a series longer than twice this is drawn as its min/max
# envelope per column (min and max of each column at their own times), so every peak shows
# and a run of any length draws in bounded time and memory.
PLOT_COLUMNS = 2000


def _rows(ds, window) -> tuple[int, int]:
    """Sample range [i0, i1) of a time window (the whole run for None)."""
    n = n_samples(ds)
    if window is None or n == 0:
        return 0, n
    t = np.asarray(ds.indexes["time"])
    return (int(np.searchsorted(t, float(window[0]), side="left")),
            int(np.searchsorted(t, float(window[1]), side="right")))


def envelope(ds, values, i0: int, i1: int, columns: int = PLOT_COLUMNS):
    """(t, v) to draw samples i0 … i1 − 1 of a series: the samples themselves if there are at
    most 2 × ``columns``, else each column's minimum and maximum at their own times, in time
    order. ``values(a, b)`` gives the series' samples a … b − 1 (read as needed)."""
    n = i1 - i0
    if n <= 2 * columns:
        return read(ds, "time", i0, i1), values(i0, i1)
    edges = np.linspace(i0, i1, columns + 1).astype(np.int64)
    idx = np.empty(2 * columns, dtype=np.int64)
    val = np.empty(2 * columns)
    per_block = max(output.BLOCK_ROWS // max(n // columns, 1), 1)
    for c0 in range(0, columns, per_block):
        c1 = min(c0 + per_block, columns)
        a, b = int(edges[c0]), int(edges[c1])
        v = values(a, b)
        for c in range(c0, c1):
            seg = v[edges[c] - a : edges[c + 1] - a]
            j_lo, j_hi = int(np.argmin(seg)), int(np.argmax(seg))
            first, second = sorted((j_lo, j_hi))
            idx[2 * c], idx[2 * c + 1] = edges[c] + first, edges[c] + second
            val[2 * c], val[2 * c + 1] = seg[first], seg[second]
    t = np.asarray(ds.indexes["time"])[idx] if "time" in ds.indexes else idx * sample_interval(ds)
    return t, val


def _series(ds, name: str, station: int = 0):
    return lambda a, b: read(ds, name, a, b, station)


def _station_labels(result) -> list[str]:
    """Each station's label in a legend ("" when the machine has one station)."""
    names = [str(n) for n in result.dataset["station"].values] if "station" in result.dataset \
        else ["upper"]
    return [""] if len(names) == 1 else [f"{n} AB" for n in names]


def shade_out_of_validity(ax, ds, i0: int = 0, i1: int | None = None) -> None:
    """Shade the intervals in which a bearing model is out of its range (``valid`` = 0), read
    block by block; intervals closer than a plot column are drawn as one."""
    i1 = n_samples(ds) if i1 is None else i1
    if i1 <= i0:
        return
    t_all = np.asarray(ds.indexes["time"])
    gap = (t_all[i1 - 1] - t_all[i0]) / PLOT_COLUMNS
    name = "valid"
    if name not in ds:
        return
    for k in range(output.n_stations(ds)):
        spans: list[list[float]] = []
        for a, _, v in blocks(ds, [name], i0=i0, i1=i1, station=k):
            bad = v[name] == 0
            edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(np.int8), [0]])))
            for s0, s1 in zip(edges[::2], edges[1::2], strict=True):
                ta, tb = t_all[a + s0], t_all[min(a + s1, i1 - 1)]
                if spans and ta - spans[-1][1] <= gap:
                    spans[-1][1] = tb
                else:
                    spans.append([ta, tb])
        for i, (ta, tb) in enumerate(spans):
            ax.axvspan(ta, tb, color="C3", alpha=0.12, lw=0,
                       label="outside the bearing model's range" if i == 0 and k == 0
                       else None)


def _label(result) -> str:
    ensure_metrics(result)
    from ..config import friction_tag

    return f"{result.config.case_name}, {friction_tag(result.config)}"


def _window(ds, window):
    if window is None:
        return ds
    return ds.sel(time=slice(float(window[0]), float(window[1])))


def _per(df, by: str, how: dict[str, str]):
    """One value per value of ``by`` (a random study has many drops per grid point): mean, min
    or max."""
    return df.groupby(by, sort=True).agg({k: v for k, v in how.items() if k in df})


def key_label(key: str) -> str:
    """Axis label of a swept key: its name and SI unit (c_Tf by the paper's symbol)."""
    if key == CTF:
        return "friction torque coefficient c_Tf"
    from ..units import si_unit_of

    unit = si_unit_of(key)
    return f"{key} [{unit[0]}]" if unit and unit[0] not in ("", "1") else key


def _short(key: str) -> str:
    return "c_Tf" if key == CTF else key.rsplit(".", 1)[-1]


def plot_orbit(result, ax=None, window: Sequence[float] | None = None,
               windows: Sequence[Sequence[float]] | None = None):
    """AB-plane orbit in mm with the clearance circle (paper Fig 4): the journal relative to its
    bearing's centre (which moves with a station's support).

    Default: the first 0.05 s after the drop and the last 0.05 s of the run.
    """
    ax = _axes(ax, figsize=(5.0, 5.0))
    ds = result.dataset
    t_end = float(ds.time[-1])
    if window is not None:
        windows = [window]
    if windows is None:
        windows = [(0.0, min(0.05, t_end)), (max(t_end - 0.05, 0.0), t_end)]
    labels = _station_labels(result)
    for a, b in windows:
        part = _window(ds, (a, b))
        for k, name in enumerate(labels):
            x, y = (part[v].isel(station=k) if "station" in part[v].dims else part[v]
                    for v in ("x", "y"))
            if "support_x" in part:
                x = x - part["support_x"].isel(station=k)
                y = y - part["support_y"].isel(station=k)
            ax.plot(x * 1e3, y * 1e3, lw=0.6, ls="-" if k == 0 else "--",
                    label=f"{name + ', ' if name else ''}{a:g}–{b:g} s")
    th = np.linspace(0.0, 2.0 * np.pi, 361)
    for c in sorted({st.clearance_m * 1e3 for st in stations(result.config)}):
        ax.plot(c * np.cos(th), c * np.sin(th), "k--", lw=1.0, label=f"clearance c = {c:.3g} mm")
    if "radial_clearance" in ds.variables:  # grown by heat: the gap at the last window's end
        i = n_samples(ds) - 1 if windows[-1][1] >= t_end else _rows(ds, windows[-1])[1] - 1
        for k, name in enumerate(labels):
            c = float(read(ds, "radial_clearance", i, i + 1, k)[0]) * 1e3
            ax.plot(c * np.cos(th), c * np.sin(th), ":", color="0.3", lw=1.0,
                    label=f"{name + ', ' if name else ''}grown clearance {c:.3g} mm at "
                    f"{float(read(ds, 'time', i, i + 1)[0]):.3g} s")
    c = max(st.clearance_m for st in stations(result.config)) * 1e3
    drawn = [float(np.max(np.hypot(line.get_xdata(), line.get_ydata()), initial=0.0))
             for line in ax.get_lines()]
    r = max(c * 1.3, max(drawn, default=0.0) * 1.05)
    ax.set(xlim=(-r, r), ylim=(-r, r), aspect="equal", xlabel="x [mm]", ylabel="y [mm]",
           title=f"orbit ({_label(result)})")
    ax.legend(fontsize=7, loc="upper right")
    return ax


def plot_normal_force(result, ax=None, window: Sequence[float] | None = None, rated: bool = True):
    """Normal force against time, log scale, with C and C0 and the force windows (paper Fig 5).

    A long run is drawn as its min/max envelope per plot column, so every peak shows."""
    ax = _axes(ax)
    ds = result.dataset
    i0, i1 = _rows(ds, window)
    for k, name in enumerate(_station_labels(result)):
        t, v = envelope(ds, _series(ds, "normal_force_peak", k), i0, i1)
        # No contact, no force: a gap in the curve, not a floor at 1 N.
        ax.semilogy(t, np.where(v > 0.0, v, np.nan), lw=0.6, alpha=1.0 if k == 0 else 0.8,
                    label=f"F_n{', ' + name if name else ''}" + (" (peak per sample)" if k == 0
                                                                 else ""))
    if rated:
        rated_lines = {(st.bearing.rated_dynamic_load_N, st.bearing.rated_static_load_N)
                       for st in stations(result.config)}
        for C, C0 in sorted(rated_lines):
            ax.axhline(C, color="C3", ls="--", lw=1.0, label=f"C = {C / 1e3:.1f} kN")
            ax.axhline(C0, color="C1", ls=":", lw=1.0, label=f"C0 = {C0 / 1e3:.1f} kN")
    t_last = float(read(ds, "time", i1 - 1, i1)[0]) if i1 > i0 else 0.0
    for a, _ in force_windows(result.config)[1:]:
        if a < t_last:
            ax.axvline(a, color="0.6", lw=0.6)
    shade_out_of_validity(ax, ds, i0, i1)
    ax.set(xlabel="time [s]", ylabel="normal force [N]", title=f"normal force ({_label(result)})")
    ax.legend(fontsize=7)
    return ax


def plot_contact_pressure(result, ax=None, window: Sequence[float] | None = None):
    """The largest Hertz contact pressure of each station (the worse race, under the largest
    ball load, per sample's located peak) against time, with the bearing model's validity
    pressure and ``analysis.contact_pressure_limit_Pa``; nothing is drawn without contact."""
    ax = _axes(ax)
    ds = result.dataset
    i0, i1 = _rows(ds, window)
    sts = stations(result.config)
    for st, name in zip(sts, _station_labels(result), strict=True):
        row = getattr(st.bearing.bearing(), "row", st.bearing.bearing())
        q = _series(ds, "max_ball_load_peak", st.index)
        t, v = envelope(ds, lambda a, b, q=q, row=row: np.maximum(*row.race_pressures(q(a, b))),
                        i0, i1)
        ax.plot(t, np.where(v > 0.0, v / 1e9, np.nan), lw=0.6,
                label=f"p_max{', ' + name if name else ''}")
    for p in sorted({float(getattr(st.bearing.bearing(), "row", st.bearing.bearing())
                           .validity_pressure_Pa) for st in sts}):
        ax.axhline(p / 1e9, color="C3", ls="--", lw=1.0, label=f"validity {p / 1e9:.3g} GPa")
    limit = result.config.analysis.contact_pressure_limit_Pa
    if limit is not None:
        ax.axhline(limit / 1e9, color="C1", ls=":", lw=1.0, label=f"limit {limit / 1e9:.3g} GPa")
    shade_out_of_validity(ax, ds, i0, i1)
    ax.set(xlabel="time [s]", ylabel="contact pressure [GPa]",
           title=f"largest Hertz contact pressure ({_label(result)})")
    ax.legend(fontsize=7)
    return ax


def plot_temperatures(result, ax=None, window: Sequence[float] | None = None):
    """Each station's network temperatures (model.md §12) in °C against time, with the
    verdict's temperature limit; the clearance's thermal change and the pair's thermal approach
    on a second axis (µm)."""
    from ..models.common.layout import THERMAL_NODES

    ds = result.dataset
    if "temperature_balls" not in ds.variables:
        raise ValueError("the run has no thermal networks to draw (its case has no "
                         "machine.stations.<name>.thermal)")
    ax = _axes(ax)
    i0, i1 = _rows(ds, window)
    sts = stations(result.config)
    styles = ("-", "--", ":")
    for st, name, ls in zip(sts, _station_labels(result), styles, strict=False):
        for j, node in enumerate(THERMAL_NODES):
            t, v = envelope(ds, _series(ds, f"temperature_{node}", st.index), i0, i1)
            ax.plot(t, v - 273.15, ls=ls, lw=0.9, color=f"C{j}",
                    label=f"{node.replace('_', ' ')}{', ' + name if name else ''}")
    limit = result.config.analysis.limits.max_temperature_K
    if limit is not None:
        ax.axhline(limit - 273.15, color="C3", ls="-.", lw=1.0,
                   label=f"limit {limit - 273.15:.4g} °C")
    ax2 = ax.twinx()
    for st, name, ls in zip(sts, _station_labels(result), styles, strict=False):
        c0 = st.clearance_m
        t, v = envelope(ds, lambda a, b, k=st.index, c0=c0: (read(ds, "radial_clearance", a, b, k) - c0),
                        i0, i1)
        ax2.plot(t, v * 1e6, ls=ls, lw=0.7, color="0.4",
                 label=f"clearance change{', ' + name if name else ''}")
        t, v = envelope(ds, _series(ds, "thermal_approach", st.index), i0, i1)
        ax2.plot(t, v * 1e6, ls=ls, lw=0.7, color="k",
                 label=f"thermal approach (preload){', ' + name if name else ''}")
    ax2.set_ylabel("thermal growth [µm]")
    shade_out_of_validity(ax, ds, i0, i1)
    ax.set(xlabel="time [s]", ylabel="temperature [°C]",
           title=f"stations' temperatures and thermal growth ({_label(result)})")
    h1, l1 = ax.get_legend_handles_labels()
    h2, l2 = ax2.get_legend_handles_labels()
    ax.legend(h1 + h2, l1 + l2, fontsize=6, ncol=2)
    return ax


def plot_shaft(result, ax=None, window: Sequence[float] | None = None,
               at_s: float | None = None):
    """A flexible rotor's deflected shape (model flexible, model.md §13): each node's lateral
    displacement ‖u‖ along the shaft at the sample nearest ``at_s``, or (None) where a
    station's journal point is farthest out in ``window`` (the whole run by default), and the
    envelope of ‖u‖ over the window; the stations and their clearances marked."""
    cfg = result.config
    if cfg.model != "flexible":
        raise ValueError(f"the run's model is {cfg.model}: only model flexible has a deflected "
                         "shape to draw")
    from ..models.flexible.pack import fe_rotor, station_nodes
    from .shaft import displacement_blocks

    ds = result.dataset
    rot = fe_rotor(cfg.machine.rotor.finite_elements)
    z = rot.nodes_m - rot.center_of_mass_m
    i0, i1 = _rows(ds, window)
    if at_s is not None:
        t_all = read(ds, "time")
        if not t_all[0] <= at_s <= t_all[-1]:
            raise ValueError(f"at_s = {at_s}: the run's samples span {t_all[0]:.6g} … "
                             f"{t_all[-1]:.6g} s")
        at_i = int(np.argmin(np.abs(t_all - at_s)))
    envelope_m = np.zeros(z.size)
    worst, worst_i, worst_q = -1.0, i0, None
    nodes = station_nodes(cfg)
    for a, b, u in displacement_blocks(ds, cfg, i0, i1):
        r = np.hypot(u[..., 0], u[..., 1])
        envelope_m = np.maximum(envelope_m, r.max(axis=0))
        if at_s is not None:
            if a <= at_i < b:
                worst_i, worst_q = at_i, r[at_i - a]
            continue
        j = int(np.argmax(np.maximum(r[:, nodes[0]], r[:, nodes[1]])))
        if r[j].max() > worst:
            worst, worst_i, worst_q = float(r[j].max()), a + j, r[j]
    if worst_q is None:  # a chosen time outside the window: its own sample
        _, _, u = next(displacement_blocks(ds, cfg, at_i, at_i + 1))
        worst_i, worst_q = at_i, np.hypot(u[0, :, 0], u[0, :, 1])
    ax = _axes(ax)
    t = float(read(ds, "time", worst_i, worst_i + 1)[0])
    ax.plot(z, worst_q * 1e3, "o-", lw=1.0, label=f"|u| at t = {t:.4g} s")
    ax.plot(z, envelope_m * 1e3, "--", lw=0.8, color="0.4", label="largest |u| over the window")
    for st, node in zip(stations(cfg), nodes, strict=True):
        ax.plot([z[node]], [st.clearance_m * 1e3], "kv", ms=7,
                label=f"{st.name} AB: clearance {st.clearance_m * 1e3:.3g} mm")
    ax.set(xlabel="axial position above the centre of mass [m]",
           ylabel="lateral displacement |u| [mm]",
           title=f"deflected shape ({_label(result)})")
    ax.legend(fontsize=7)
    return ax


def plot_axial(result, ax=None, window: Sequence[float] | None = None):
    """Axial position z in mm against time, with the end face of the inner ring (paper Fig 7)."""
    ensure_metrics(result)
    ax = _axes(ax)
    ds = _window(result.dataset, window if window is not None else (0.0, 0.05))
    ax.plot(ds.time, ds.z * 1e3, lw=0.8, label="z")
    g = result.config.machine.axial.gap_m * 1e3
    if "support_z" in ds:  # the face moves with its axially mounted housing
        ax.plot(ds.time, (ds.support_z * 1e3 - g), "k--", lw=1.0,
                label=f"end face, z = s_z − {g:.3g} mm")
    else:
        ax.axhline(-g, color="k", ls="--", lw=1.0, label=f"end face, z = −{g:.3g} mm")
    shade_out_of_validity(ax, result.dataset, *_rows(result.dataset, window if window is not None
                                                     else (0.0, 0.05)))
    s = result.summary
    ax.set(xlabel="time [s]", ylabel="axial position [mm]",
           title=f"axial motion ({_label(result)}): {s.get('n_axial_bounces', '?')} bounces, "
           f"steady z = {s.get('steady_axial_position_m', np.nan) * 1e3:.3f} mm")
    ax.legend(fontsize=7)
    return ax


def plot_whirl(result, ax=None, window: Sequence[float] | None = None):
    """Filtered whirl speed, spin speed and inner-ring speed against time, T_t marked (a long
    run as min/max envelopes per plot column)."""
    ensure_metrics(result)
    ax = _axes(ax)
    ds = result.dataset
    i0, i1 = _rows(ds, window)
    f_s = filter_length_s(result.config)
    labels = _station_labels(result)
    for k, name in enumerate(labels):
        at = f", {name}" if name else ""
        t, w = envelope(ds, lambda a, b, k=k: whirl_speed_rows(ds, "whirl_angle", a, b, f_s, k),
                        i0, i1)
        ax.plot(t, w, lw=0.8, label=f"whirl speed{at} (1 spin period average)")
    ax.plot(*envelope(ds, _series(ds, "spin_speed"), i0, i1), lw=0.8, ls="--",
            label="spin speed Ω")
    for k, name in enumerate(labels):
        ax.plot(*envelope(ds, _series(ds, "inner_ring_speed", k), i0, i1), lw=0.8, ls=":",
                label=f"inner-ring speed β̇{', ' + name if name else ''}")
    shade_out_of_validity(ax, ds, i0, i1)
    tt = result.summary.get("transition_time_s", np.nan)
    if np.isfinite(tt):
        ax.axvline(tt, color="C3", lw=0.8, label=f"T_t = {tt:.3f} s")
    ax.set(xlabel="time [s]", ylabel="speed [rad/s]",
           title=f"whirl: {result.summary.get('whirl_direction', '?')} ({_label(result)})")
    ax.legend(fontsize=7)
    return ax


def plot_spin_bands(result):
    """A coast-down's whirl and forces against spin speed: each station's mean whirl speed and
    largest normal force per band of spin speed (the summary's ``*_by_spin_band_*``), with the
    spin speed itself as the forward limit α̇ = Ω for reference."""
    import matplotlib.pyplot as plt

    ensure_metrics(result)
    s = result.summary
    edges = np.asarray(s["spin_band_edges_rad_s"])
    mid = 0.5 * (edges[:-1] + edges[1:])
    _, (a1, a2) = plt.subplots(2, 1, figsize=(7.0, 5.6), sharex=True, layout="constrained")
    for st, label in zip(stations(result.config), _station_labels(result), strict=True):
        a1.plot(mid, s[f"{st.name}_whirl_speed_mean_by_spin_band_rad_s"], "o-", ms=4, lw=0.8,
                label=label or "whirl")
        a2.semilogy(mid, s[f"{st.name}_max_normal_force_by_spin_band_N"], "o-", ms=4, lw=0.8,
                    label=label or "max F_n")
    a1.plot(mid, mid, "k:", lw=0.8, label="α̇ = Ω")
    a1.axhline(0.0, color="0.6", lw=0.6)
    a1.set(ylabel="mean whirl speed [rad/s]", title=f"against spin speed ({_label(result)})")
    a2.set(xlabel="spin speed Ω [rad/s]", ylabel="max normal force [N]")
    a2.invert_xaxis()  # a coast-down reads left to right
    for ax in (a1, a2):
        ax.legend(fontsize=7)
    return a1


def plot_whirl_by(runs: Any, ax=None, by: str = CTF):
    """Whirl speed All and Steady against the swept key ``by`` (c_Tf: the paper's Fig 3),
    marked by direction.

    ``runs``: a sequence of Results or a study table (one row per run, see ``study_frame``).
    """
    ax = _axes(ax)
    df = study_frame(runs, by).sort_values(by)
    agg = _per(df, by, {"whirl_speed_all_mean_rad_s": "mean", "whirl_speed_all_min_rad_s": "min",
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
            ax.scatter(part[by], part["whirl_speed_final_rad_s"], marker=m, s=30, zorder=3,
                       label=f"final, {d}")
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set(xlabel=key_label(by), ylabel="whirl speed [rad/s]",
           title=f"whirl speed against {_short(by)}")
    ax.legend(fontsize=7)
    return ax


def plot_max_force_by(runs: Any, ax=None, by: str = CTF):
    """Windowed maximum normal force against the swept key ``by`` (c_Tf: the paper's Fig 6),
    with the rated dynamic load."""
    ax = _axes(ax)
    df = study_frame(runs, by).sort_values(by)
    cols = sorted(c for c in df.columns if c.startswith("max_normal_force_by_window_N["))
    windows = df.attrs.get("force_windows_s", [])
    agg = _per(df, by, {c: "max" for c in cols})
    for i, col in enumerate(cols):
        lab = f"{windows[i][0]:g}–{windows[i][1]:g} s" if i < len(windows) else col
        ax.semilogy(agg.index, agg[col], "o-", ms=4, lw=0.8, label=lab)
    if "rated_dynamic_load_N" in df:
        C = float(df["rated_dynamic_load_N"].iloc[0])
        ax.axhline(C, color="C3", ls="--", lw=1.0, label=f"C = {C / 1e3:.1f} kN")
    ax.set(xlabel=key_label(by), ylabel="max normal force [N]",
           title=f"maximum normal force by window against {_short(by)}")
    ax.legend(fontsize=7)
    return ax


def plot_backward_probability(table: Any, ax=None, confidence: float = 0.95, by: str = CTF):
    """Probability of backward whirl against the swept key ``by`` with exact binomial intervals
    (random study)."""
    from .stats import backward_probability

    ax = _axes(ax)
    df = study_frame(table, by)
    p = backward_probability(df, by=by, confidence=confidence)
    yerr = np.vstack([p["p_backward"] - p["ci_low"], p["ci_high"] - p["p_backward"]])
    ax.errorbar(p[by], p["p_backward"], yerr=yerr, fmt="o-", ms=4, lw=0.8, capsize=3,
                label=f"P(backward), {confidence:.0%} Clopper–Pearson")
    ax.set(xlabel=key_label(by), ylabel="probability of backward whirl",
           ylim=(-0.03, 1.03), title=f"backward whirl probability ({int(p['n'].sum())} valid drops)")
    ax.legend(fontsize=7)
    return ax


def plot_force_distribution(table: Any, ax=None, window: int = 0, by: str = CTF):
    """Distribution of a window's maximum normal force per value of ``by`` (box plot), with C."""
    ax = _axes(ax)
    df = study_frame(table, by)
    col = f"max_normal_force_by_window_N[{window}]"
    groups = [(c, g[col].dropna().values) for c, g in df.groupby(by, sort=True)]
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
    ax.set(xlabel=key_label(by), ylabel="max normal force [N]",
           title=f"maximum normal force in {lab}, distribution over drops")
    return ax


def plot_backward_map(table: Any, x: str, y: str, confidence: float = 0.95):
    """Two maps over a grid of two swept keys (random study): P(backward) with k/n and its
    interval written in each cell, and the median first-window maximum normal force (log
    colours). Log axes for keys swept geometrically."""
    import matplotlib.pyplot as plt

    from .stats import backward_probability_map

    m = backward_probability_map(study_frame(table, x), x, y, confidence)
    xs, ys = np.sort(m[x].unique()), np.sort(m[y].unique())
    p = np.full((ys.size, xs.size), np.nan)
    f = np.full_like(p, np.nan)
    text = {}
    for _, r in m.iterrows():
        i, j = int(np.searchsorted(ys, r[y])), int(np.searchsorted(xs, r[x]))
        p[i, j], f[i, j] = r["p_backward"], r["median_first_window_force_N"]
        text[i, j] = (f"{int(r['n_backward'])}/{int(r['n'])}\n"
                      f"[{r['ci_low']:.2f}, {r['ci_high']:.2f}]")
    fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.4), layout="constrained")
    im = axes[0].imshow(p, origin="lower", vmin=0.0, vmax=1.0, cmap="RdYlGn_r", aspect="auto")
    fig.colorbar(im, ax=axes[0], label="P(backward)")
    for (i, j), t in text.items():
        axes[0].text(j, i, t, ha="center", va="center", fontsize=6)
    from matplotlib.colors import LogNorm

    finite = f[np.isfinite(f) & (f > 0)]
    norm = LogNorm(finite.min(), finite.max()) if finite.size else None
    im = axes[1].imshow(f, origin="lower", norm=norm, cmap="viridis", aspect="auto")
    fig.colorbar(im, ax=axes[1], label="median max F_n in the first window [N]")
    for (i, j) in text:
        if np.isfinite(f[i, j]):
            axes[1].text(j, i, f"{f[i, j]:.3g}", ha="center", va="center", fontsize=6,
                         color="w")
    for ax, title in zip(axes, (f"P(backward), {confidence:.0%} Clopper–Pearson",
                                "first-window maximum normal force (median)"), strict=True):
        ax.set_xticks(range(xs.size), [f"{v:.3g}" for v in xs], fontsize=7)
        ax.set_yticks(range(ys.size), [f"{v:.3g}" for v in ys], fontsize=7)
        ax.set(xlabel=key_label(x), ylabel=key_label(y), title=title)
    return axes[0]


# The names these had while studies were drawn against c_Tf only.
plot_whirl_vs_ctf = plot_whirl_by
plot_max_force_vs_ctf = plot_max_force_by

PLOT_KINDS = {
    "orbit": plot_orbit,
    "normal-force": plot_normal_force,
    "contact-pressure": plot_contact_pressure,
    "temperatures": plot_temperatures,
    "shaft": plot_shaft,
    "axial": plot_axial,
    "whirl": plot_whirl,
}


def forces_figure(reconstruction, overlay=None):
    """The reconstructed normal force of each station with its ±1 σ band
    (``rotordrop.reconstruct``), a run's normal force over it where given (the machine
    simulated at the estimate, say)."""
    import matplotlib.pyplot as plt

    names = list(reconstruction.normal_force_N)
    fig, axes = plt.subplots(len(names), 1, figsize=(7.0, 2.6 * len(names)), sharex=True,
                             layout="constrained", squeeze=False)
    t = reconstruction.time_s
    for ax, st in zip(axes[:, 0], names, strict=True):
        f = reconstruction.normal_force_N[st] / 1e3
        s = reconstruction.normal_force_sd_N[st] / 1e3
        ax.fill_between(t, f - s, f + s, color="C0", alpha=0.3, lw=0, label="±1 σ")
        ax.plot(t, f, color="C0", lw=0.8, label="reconstructed")
        if overlay is not None:
            ds = overlay.dataset
            k = [str(v) for v in ds["station"].values].index(st) if st in [
                str(v) for v in ds["station"].values] else None
            if k is not None:
                ax.plot(ds["time"].values, ds["normal_force"].values[:, k] / 1e3, color="C3",
                        lw=0.6, label="simulated")
        ax.set_ylabel(f"{st}: F_n [kN]")
        ax.legend(loc="upper right", fontsize=8)
    axes[-1, 0].set_xlabel("time [s]")
    cal = reconstruction.meta.get("calibration", {})
    if cal:
        axes[0, 0].set_title(f"contact force from the record (q = {reconstruction.q:g}; "
                             f"peaks {cal['peak_error_rms']:.0%} RMS on the case)", fontsize=9)
    return fig
