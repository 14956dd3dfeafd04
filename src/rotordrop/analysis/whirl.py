"""Transition time of a forward whirl (Sun et al. 2021; model.md §9).

The whirl verdict and the filtered whirl speed are the solver's own (:mod:`rotordrop.touchdown.
whirl`), re-exported here. The paper's transition time T_t is "the time after which the whirl
speed fluctuates within 2 % of its steady value". A steady value taken at the end of the run
would make T_t grow with the run's length (the spin, and with it the forward whirl, slowly
winds down), so the steady value here is the one found ahead: the mean of the filtered whirl
speed at the end of a fixed horizon (``analysis.transition_horizon_s``), and the whirl must stay
within the tolerance of it over that horizon.
"""

from __future__ import annotations

import numpy as np

from ..touchdown.whirl import classify_whirl, filtered_whirl_speed

__all__ = ["classify_whirl", "filtered_whirl_speed", "transition_time_paper",
           "transition_time_sliding"]

def transition_time_paper(t: np.ndarray, w: np.ndarray, horizon_s: float, window_s: float,
                          tolerance: float) -> float:
    """T_t by the paper's rule against the steady value found ahead: the first t0 such that
    |ᾱ̇(t) − m| ≤ tolerance · |m| for every t in [t0, t0 + horizon_s], m the mean of ᾱ̇ over the
    last ``window_s`` of that horizon. Near the end of the run the horizon is cut at the end
    (the paper's rule against the final value), and t0 must leave at least min(horizon, half
    the run) after it, so that a quiet last window alone never counts as settled. NaN if it
    never settles."""
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    if t.size < 3:
        return float("nan")
    dt = float(t[1] - t[0])
    n_h = max(round(horizon_s / dt), 1)
    n_w = max(round(window_s / dt), 1)
    n = t.size
    csum = np.concatenate([[0.0], np.cumsum(w)])
    last_candidate = n - 1 - min(n_h, (n - 1) // 2)
    size = n_h + 1
    # Candidates in blocks from the start, so that a run that settles early costs little.
    block = max(n_h, 20_000)
    for i0 in range(0, last_candidate + 1, block):
        i1 = min(i0 + block, last_candidate + 1)
        idx = np.arange(i0, i1)
        end = np.minimum(idx + n_h, n - 1)  # last sample of each horizon
        start = np.maximum(end - n_w, 0)
        m = (csum[end + 1] - csum[start]) / (end + 1 - start)
        # Running max/min of ᾱ̇ over [i, i + n_h]; "nearest" repeats the last sample, which
        # is the horizon cut at the end of the run.
        seg = w[i0 : min(i1 - 1 + n_h, n - 1) + 1]
        hi = maximum_filter1d(seg, size, origin=-(size // 2), mode="nearest")[: i1 - i0]
        lo = minimum_filter1d(seg, size, origin=-(size // 2), mode="nearest")[: i1 - i0]
        band = tolerance * np.abs(m)
        ok = np.flatnonzero((hi - m <= band) & (m - lo <= band))
        if ok.size:
            return float(t[i0 + ok[0]])
    return float("nan")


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
