"""Whirl speed, whirl direction and transition time (Sun et al. 2021; model.md §9).

The paper judges a touchdown by its revolution (whirl) speed α̇ = (x ẏ − y ẋ)/r². The raw
signal spikes whenever contact is lost, so every statistic here uses its moving average over
one spin period, computed exactly from the unwrapped whirl angle that the solver integrates.
"""

from __future__ import annotations

from typing import Literal

import numpy as np

WhirlDirection = Literal["forward", "backward", "irregular", "no_contact"]


def filtered_whirl_speed(t: np.ndarray, whirl_angle: np.ndarray, window_s: float) -> np.ndarray:
    """Moving average of α̇ over ``window_s``: (α(t + w/2) − α(t − w/2)) / w, shrunk at the ends.

    α is unwrapped, so the centred difference of α over the window *is* the window mean of α̇.
    """
    if t.size < 2:
        return np.zeros_like(t)
    lo = np.clip(t - 0.5 * window_s, t[0], t[-1])
    hi = np.clip(t + 0.5 * window_s, t[0], t[-1])
    span = hi - lo
    a_lo = np.interp(lo, t, whirl_angle)
    a_hi = np.interp(hi, t, whirl_angle)
    out = np.empty_like(t)
    ok = span > 0.0
    out[ok] = (a_hi[ok] - a_lo[ok]) / span[ok]
    out[~ok] = 0.0
    return out


def classify_whirl(
    t: np.ndarray,
    whirl_filtered: np.ndarray,
    ring_speed: np.ndarray,
    spin_speed: np.ndarray,
    *,
    had_contact: bool,
    stopped_on_backward_whirl: bool,
    end_window_s: float,
    ring_stopped_speed_rad_s: float,
    irregular_fluctuation: float,
) -> WhirlDirection:
    """The documented rule, applied to the end window [t_end − end_window_s, t_end]:

    * ``no_contact``: the rotor never touched the inner ring radially;
    * ``backward``: the run stopped on the paper's backward-whirl rule, or the mean filtered
      whirl speed is negative and the inner ring has stopped (|β̇| below the stop threshold)
      or |α̇| exceeds 2Ω (dry whip);
    * ``forward``: the filtered whirl speed is positive throughout the window and its
      fluctuation (max − min)/mean stays below ``irregular_fluctuation`` (persistence);
    * ``irregular``: anything else (bouncing, a wandering or sign-changing whirl).
    """
    if not had_contact:
        return "no_contact"
    if stopped_on_backward_whirl:
        return "backward"
    win = t >= t[-1] - end_window_s - 1e-12
    w = whirl_filtered[win]
    mean = float(np.mean(w))
    omega = float(np.mean(spin_speed[win]))
    ring = float(np.mean(np.abs(ring_speed[win])))
    if mean < 0.0 and (ring < ring_stopped_speed_rad_s or abs(mean) > 2.0 * abs(omega)):
        return "backward"
    if mean > 0.0 and np.all(w > 0.0) and (w.max() - w.min()) / mean < irregular_fluctuation:
        return "forward"
    return "irregular"


def transition_time_paper(t: np.ndarray, w: np.ndarray, steady: float, tolerance: float) -> float:
    """T_t by the paper's rule: the first t0 after which |ᾱ̇ − ᾱ̇_ss| ≤ tolerance · |ᾱ̇_ss|."""
    dev = np.abs(w - steady)
    tail_max = np.maximum.accumulate(dev[::-1])[::-1]
    ok = np.nonzero(tail_max <= tolerance * abs(steady))[0]
    return float(t[ok[0]]) if ok.size else float("nan")


def transition_time_sliding(t: np.ndarray, w: np.ndarray, window_s: float, tolerance: float) -> float:
    """T_t, sliding-window variant (robust to the slow spin-down): the first t0 after which
    (max − min) of ᾱ̇ over every window of ``window_s`` stays below tolerance × its mean."""
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    if t.size < 3:
        return float("nan")
    dt = float(t[1] - t[0])
    n = max(round(window_s / dt) + 1, 2)
    if n > t.size:
        return float("nan")
    # Windows starting at sample k cover k … k + n − 1 (origin shifts the filter forward).
    origin = -(n // 2)
    hi = maximum_filter1d(w, n, origin=origin, mode="nearest")[: t.size - n + 1]
    lo = minimum_filter1d(w, n, origin=origin, mode="nearest")[: t.size - n + 1]
    csum = np.concatenate([[0.0], np.cumsum(w)])
    mean = (csum[n:] - csum[:-n]) / n
    good = (hi - lo) <= tolerance * np.abs(mean)
    bad_after = np.flip(np.logical_or.accumulate(np.flip(~good)))
    ok = np.nonzero(~bad_after)[0]
    return float(t[ok[0]]) if ok.size else float("nan")
