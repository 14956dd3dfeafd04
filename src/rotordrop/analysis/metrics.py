"""The paper's touchdown metrics for one run, computed on its dataset (model.md §9).

Windowed maxima use the peak-hold channels, which keep the largest value over every accepted
step between two output samples, so a short impact is never lost to the 10 kHz resampling.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from ..config import Config
from ..touchdown.whirl import WhirlVerdict, classify_whirl, filter_length_s, filtered_whirl_speed
from .whirl import transition_time_paper, transition_time_sliding

NAN = float("nan")


def verdict_window(cfg: Config, t_end: float) -> tuple[float, float]:
    """The window of the whirl verdict: the paper's check window when the run reached the check
    time, else the run's end window."""
    t1 = cfg.stop.whirl_check_time_s
    if t_end >= t1 - 1e-12:
        return t1 - cfg.stop.whirl_check_window_s, t1
    return max(t_end - cfg.analysis.final_window_s, 0.0), t_end


def whirl_verdicts(ds: xr.Dataset, cfg: Config, t_end: float, had_contact: bool,
                   suffix: str = "") -> tuple[WhirlVerdict, WhirlVerdict]:
    """(verdict at the check window, verdict over the end window) for the AB named by ``suffix``."""
    var = ds.variables  # plain arrays: no DataArray per access
    t = var["time"].values
    args = (t, var["whirl_angle" + suffix].values, var["inner_ring_speed" + suffix].values,
            var["spin_speed"].values)
    kw = {"filter_s": filter_length_s(cfg), "had_contact": had_contact,
          "ring_stopped_speed_rad_s": cfg.stop.ring_stopped_fraction * cfg.initial_state.spin_speed_rad_s}
    t0, t1 = verdict_window(cfg, t_end)
    at_check = classify_whirl(*args, t0, t1, **kw)
    final = classify_whirl(*args, max(float(t[-1]) - cfg.analysis.final_window_s, 0.0),
                           float(t[-1]), **kw)
    return at_check, final


def windowed_maxima(t: np.ndarray, peak: np.ndarray, windows, t_end: float) -> list[float]:
    """max of a peak-hold channel per [start, end) window; NaN where the run did not reach.

    Sample k holds the peak over (t[k−1], t[k]], so it belongs to the window containing that
    interval; the last window is closed at its end.
    """
    out = []
    for a, b in windows:
        if a >= t_end:
            out.append(NAN)
            continue
        sel = (t > a) & (t <= b) if a > 0.0 else (t <= b)
        out.append(float(peak[sel].max()) if np.any(sel) else NAN)
    return out


def contact_onsets_by_window(t: np.ndarray, flag: np.ndarray, windows, t_end: float) -> list[float]:
    """Contact onsets (0 → 1 of a sampled contact flag) per [start, end) window; NaN where the
    run did not reach. Sampled at the output rate, so two onsets within one output interval
    count once (the solver's own counters count every located event)."""
    on = np.zeros(t.size, dtype=bool)
    if t.size:
        on[0] = flag[0] == 1
        on[1:] = (flag[1:] == 1) & (flag[:-1] == 0)
    out = []
    for a, b in windows:
        if a >= t_end:
            out.append(NAN)
            continue
        sel = (t >= a) & (t < b)
        out.append(float(np.count_nonzero(on & sel)))
    return out


def first_time_above(t: np.ndarray, peak: np.ndarray, threshold: float) -> float:
    """First output time whose peak-hold value exceeds ``threshold`` (NaN if never)."""
    idx = np.nonzero(peak > threshold)[0]
    return float(t[idx[0]]) if idx.size else NAN


def touchdown_metrics(ds: xr.Dataset, cfg: Config, stats: dict[str, float]) -> dict[str, Any]:
    """Metrics that other parts rely on (keys documented in the analysis issue), flat and
    JSON-ready; NaN where a metric does not exist for this run."""
    var = ds.variables  # plain arrays: no DataArray per access
    a = cfg.analysis
    t = var["time"].values
    t_end = float(stats.get("t_reached_s", t[-1] if t.size else 0.0))
    w = filtered_whirl_speed(t, var["whirl_angle"].values, filter_length_s(cfg))
    had_contact = bool(np.isfinite(stats.get("first_radial_contact_s", NAN)))
    verdict, final = whirl_verdicts(ds, cfg, t_end, had_contact)
    end = t >= t[-1] - a.final_window_s - 1e-12
    steady_speed = float(np.mean(w[end]))
    t0 = stats.get("first_radial_contact_s", NAN)
    after = t >= t0 if had_contact else np.zeros_like(t, dtype=bool)
    tt = tt_s = NAN
    if final.direction == "forward":
        tt = transition_time_paper(t[after], w[after], a.transition_horizon_s,
                                   a.final_window_s, a.transition_tolerance)
        tt_s = transition_time_sliding(t[after], w[after], a.transition_window_s,
                                       a.transition_tolerance)
    steady = t >= tt if np.isfinite(tt) else np.zeros_like(t, dtype=bool)

    def stats3(sel: np.ndarray) -> tuple[float, float, float]:
        if not np.any(sel):
            return NAN, NAN, NAN
        return float(np.mean(w[sel])), float(np.min(w[sel])), float(np.max(w[sel]))

    all_mean, all_min, all_max = stats3(after)
    st_mean, st_min, st_max = stats3(steady)
    windows = [list(map(float, win)) for win in a.force_windows_s]
    fn_win = windowed_maxima(t, var["normal_force_peak"].values, windows, t_end)
    ff_win = windowed_maxima(t, var["tangential_friction_peak"].values, windows, t_end)
    fz_win = windowed_maxima(t, var["axial_force_peak"].values, windows, t_end)
    C = float(cfg.auxiliary_bearing.rated_dynamic_load_N)
    C0 = float(cfg.auxiliary_bearing.rated_static_load_N)
    fn_max = float(max(stats.get("max_normal_force_N", 0.0),
                       var["normal_force_peak"].values.max(initial=0.0)))
    n_ax = int(stats.get("n_axial_contacts", 0))
    bearing = cfg.auxiliary_bearing.bearing()
    q_valid = getattr(bearing, "row", bearing).validity_ball_load_N
    out: dict[str, Any] = {
        "whirl_direction": verdict.direction,
        "whirl_kind": verdict.kind,
        "whirl_verdict_window_s": list(verdict_window(cfg, t_end)),
        "final_whirl_direction": final.direction,
        "final_whirl_kind": final.kind,
        "whirl_filter_s": filter_length_s(cfg),
        "transition_time_s": tt,
        "transition_time_sliding_s": tt_s,
        "whirl_speed_all_mean_rad_s": all_mean,
        "whirl_speed_all_min_rad_s": all_min,
        "whirl_speed_all_max_rad_s": all_max,
        "whirl_speed_steady_mean_rad_s": st_mean,
        "whirl_speed_steady_min_rad_s": st_min,
        "whirl_speed_steady_max_rad_s": st_max,
        "whirl_speed_final_rad_s": steady_speed,
        "whirl_speed_at_check_rad_s": (verdict.mean_whirl_speed_rad_s
                                       if t_end >= cfg.stop.whirl_check_time_s - 1e-12 else NAN),
        "force_windows_s": windows,
        "max_normal_force_by_window_N": fn_win,
        "max_tangential_force_by_window_N": ff_win,
        "max_axial_force_by_window_N": fz_win,
        "rated_dynamic_load_N": float(C),
        "rated_static_load_N": float(C0),
        "max_normal_force_over_C": fn_max / C,
        "max_normal_force_over_C0": fn_max / C0,
        "max_normal_force_over_C_by_window": [f / C for f in fn_win],
        "exceeds_rated_dynamic_load": bool(fn_max > C),
        "exceeds_rated_static_load": bool(fn_max > C0),
        "max_ball_load_N": float(var["max_ball_load_peak"].values.max(initial=0.0)),
        "validity_ball_load_N": float(q_valid),
        "max_radial_deflection_m": float(var["radial_deflection_peak"].values.max(initial=0.0)),
        "final_radial_deflection_m": float(var["radial_deflection_peak"].values[end].max(initial=0.0)),
        "max_axial_deflection_m": float(var["axial_deflection_peak"].values.max(initial=0.0)),
        "n_axial_bounces": max(n_ax - 1, 0),
        "n_axial_contacts_by_window": contact_onsets_by_window(t, var["axial_contact"].values, windows,
                                                                t_end),
        "n_radial_contacts_by_window": contact_onsets_by_window(t, var["radial_contact"].values,
                                                                 windows, t_end),
        "n_radial_contacts_early": contact_onsets_by_window(
            t, var["radial_contact"].values, [[0.0, a.early_window_s]], t_end)[0],
        "max_normal_force_early_N": windowed_maxima(t, var["normal_force_peak"].values,
                                                    [[0.0, a.early_window_s]], t_end)[0],
        "first_time_above_force_threshold_s": first_time_above(t, var["normal_force_peak"].values,
                                                               a.force_threshold_N),
        "steady_axial_position_m": float(np.mean(var["z"].values[end])),
    }
    for path in ("cylinder_friction", "axial_friction", "face_friction", "ring_friction", "damping"):
        out[f"energy_{path}_J"] = float(var[f"energy_{path}"].values[-1])
    out["unbalance_work_J"] = float(var["work_unbalance"].values[-1])
    if "whirl_angle_lower" in ds:
        out.update(lower_bearing_metrics(ds, cfg, stats, windows, t_end))
        # The machine's verdict is the worse of its two ABs (the stop rule reads both).
        out["upper_whirl_direction"] = out["whirl_direction"]
        out["upper_whirl_kind"] = out["whirl_kind"]
        for key in ("whirl_direction", "whirl_kind"):
            pair = (out[key], out[f"lower_{key}"])
            out[key] = min(pair, key=WHIRL_SEVERITY.index)
    return out


# Most severe first: a rotor with one AB in backward whirl is in backward whirl.
WHIRL_SEVERITY = ("backward", "dry_whip", "backward_rub", "irregular", "forward", "no_contact")


def lower_bearing_metrics(ds: xr.Dataset, cfg: Config, stats: dict[str, float],
                          windows: list[list[float]], t_end: float) -> dict[str, Any]:
    """Model B's lower AB: the same judgement as the upper one, keys prefixed ``lower_``."""
    var = ds.variables  # plain arrays: no DataArray per access
    from ..touchdown.pack import lower_bearing_values

    a = cfg.analysis
    t = var["time"].values
    w = filtered_whirl_speed(t, var["whirl_angle_lower"].values, filter_length_s(cfg))
    had = bool(np.isfinite(stats.get("first_radial_contact_lower_s", NAN)))
    verdict, final = whirl_verdicts(ds, cfg, t_end, had, "_lower")
    end = t >= t[-1] - a.final_window_s - 1e-12
    ab = lower_bearing_values(cfg)["bearing"]
    C = float(ab.rated_dynamic_load_N)
    C0 = float(ab.rated_static_load_N)
    fn = windowed_maxima(t, var["normal_force_lower_peak"].values, windows, t_end)
    fn_max = float(var["normal_force_lower_peak"].values.max(initial=0.0))
    return {
        "lower_whirl_direction": verdict.direction,
        "lower_whirl_kind": verdict.kind,
        "lower_final_whirl_direction": final.direction,
        "lower_final_whirl_kind": final.kind,
        "lower_whirl_speed_final_rad_s": float(np.mean(w[end])),
        "lower_first_radial_contact_s": float(stats.get("first_radial_contact_lower_s", NAN)),
        "lower_n_radial_contacts": int(stats.get("n_radial_contacts_lower", 0)),
        "lower_max_normal_force_N": fn_max,
        "lower_max_normal_force_by_window_N": fn,
        "lower_max_tangential_force_by_window_N": windowed_maxima(
            t, var["tangential_friction_lower_peak"].values, windows, t_end),
        "lower_rated_dynamic_load_N": C,
        "lower_rated_static_load_N": C0,
        "lower_max_normal_force_over_C": fn_max / C,
        "lower_exceeds_rated_dynamic_load": bool(fn_max > C),
        "lower_exceeds_rated_static_load": bool(fn_max > C0),
        "lower_max_radial_deflection_m": float(var["radial_deflection_lower_peak"].values.max(initial=0.0)),
        "lower_max_ball_load_N": float(var["max_ball_load_lower_peak"].values.max(initial=0.0)),
        "lower_final_inner_ring_speed_rad_s": float(var["inner_ring_speed_lower"].values[-1]),
    }


def ensure_metrics(result):
    """The result with the analysis metrics in its summary (runs saved before they existed)."""
    if "whirl_direction" not in result.summary:
        result.summary.update(touchdown_metrics(result.dataset, result.config,
                                                result.stats))
    return result
