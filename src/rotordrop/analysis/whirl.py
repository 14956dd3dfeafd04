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

from ..touchdown import output
from ..touchdown.whirl import classify_whirl, filtered_whirl_speed

__all__ = ["classify_whirl", "filtered_whirl_speed", "transition_time_paper",
           "transition_time_paper_rows", "transition_time_sliding", "transition_time_sliding_rows"]

def transition_time_paper(t: np.ndarray, w: np.ndarray, horizon_s: float, window_s: float,
                          tolerance: float) -> float:
    """T_t by the paper's rule against the steady value found ahead: the first t0 such that
    ‖ᾱ̇(t) − m‖ ≤ tolerance · ‖m‖ for every t in [t0, t0 + horizon_s], m the mean of ᾱ̇ over the
    last ``window_s`` of that horizon. Near the end of the run the horizon is cut at the end
    (the paper's rule against the final value), and t0 must leave at least min(horizon, half
    the run) after it, so that a quiet last window alone never counts as settled. NaN if it
    never settles."""
    return transition_time_paper_rows(t.size, lambda i: float(t[i]), lambda a, b: w[a:b],
                                      horizon_s, window_s, tolerance)


def transition_time_paper_rows(n: int, t_at, w_rows, horizon_s: float, window_s: float,
                               tolerance: float) -> float:
    """``transition_time_paper`` on samples read as needed: ``t_at(i)`` the time of sample i,
    ``w_rows(a, b)`` the filtered whirl speed of samples a … b − 1 (a run of any length is
    judged in bounded memory, with the same arithmetic as on whole arrays)."""
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    if n < 3:
        return float("nan")
    dt = t_at(1) - t_at(0)
    n_h = max(round(horizon_s / dt), 1)
    n_w = max(round(window_s / dt), 1)
    last_candidate = n - 1 - min(n_h, (n - 1) // 2)
    size = n_h + 1
    sums = _PrefixSums(w_rows)
    # Candidates in blocks from the start, so that a run that settles early costs little.
    block = max(n_h, 20_000)
    for i0 in range(0, last_candidate + 1, block):
        i1 = min(i0 + block, last_candidate + 1)
        idx = np.arange(i0, i1)
        end = np.minimum(idx + n_h, n - 1)  # last sample of each horizon
        start = np.maximum(end - n_w, 0)
        hi_row = min(i1 - 1 + n_h, n - 1)
        csum = sums.upto(int(start[0]), hi_row + 1)
        m = (csum(end + 1) - csum(start)) / (end + 1 - start)
        # Running max/min of ᾱ̇ over [i, i + n_h]; "nearest" repeats the last sample, which
        # is the horizon cut at the end of the run.
        seg = w_rows(i0, hi_row + 1)
        hi = maximum_filter1d(seg, size, origin=-(size // 2), mode="nearest")[: i1 - i0]
        lo = minimum_filter1d(seg, size, origin=-(size // 2), mode="nearest")[: i1 - i0]
        band = tolerance * np.abs(m)
        ok = np.flatnonzero((hi - m <= band) & (m - lo <= band))
        if ok.size:
            return float(t_at(i0 + ok[0]))
    return float("nan")


class _PrefixSums:
    """The prefix sums S_k = w_0 + … + w_{k−1} of a series read in increasing windows, kept
    only over the window asked for: each S_k is the same sequential sum as
    ``np.cumsum`` over the whole series gives."""

    def __init__(self, w_rows) -> None:
        self._w = w_rows
        self._k0 = 0  # S_k for k = _k0 … _k0 + len(_s) − 1
        self._s = np.zeros(1)

    def upto(self, k_lo: int, k_hi: int):
        """Make S_{k_lo} … S_{k_hi} available (k_lo never decreases); returns S as a function
        of an index array."""
        have = self._k0 + self._s.size - 1
        if k_hi > have:
            ext = np.cumsum(np.concatenate([self._s[-1:], self._w(have, k_hi)]))
            self._s = np.concatenate([self._s, ext[1:]])
        drop = k_lo - self._k0
        if drop > 0:
            self._s = self._s[drop:]
            self._k0 = k_lo
        k0, s = self._k0, self._s
        return lambda k: s[np.asarray(k) - k0]


def transition_time_sliding(t: np.ndarray, w: np.ndarray, window_s: float, tolerance: float) -> float:
    """T_t, sliding-window variant (robust to the slow spin-down): the first t0 after which
    (max − min) of ᾱ̇ over every window of ``window_s`` stays below tolerance × its mean."""
    return transition_time_sliding_rows(t.size, lambda i: float(t[i]), lambda a, b: w[a:b],
                                        window_s, tolerance)


def transition_time_sliding_rows(n_samples: int, t_at, w_rows, window_s: float,
                                 tolerance: float, block: int | None = None) -> float:
    """``transition_time_sliding`` on samples read as needed (see
    ``transition_time_paper_rows``): one pass in blocks, remembering the last window that is
    not settled."""
    from scipy.ndimage import maximum_filter1d, minimum_filter1d

    if n_samples < 3:
        return float("nan")
    dt = t_at(1) - t_at(0)
    n = max(round(window_s / dt) + 1, 2)
    n_windows = n_samples - n + 1
    if n_windows < 1:
        return float("nan")
    # Windows starting at sample k cover k … k + n − 1 (origin shifts the filter forward).
    origin = -(n // 2)
    sums = _PrefixSums(w_rows)
    block = output.BLOCK_ROWS if block is None else block
    last_bad = -1
    for k0 in range(0, n_windows, block):
        k1 = min(k0 + block, n_windows)
        seg = w_rows(k0, k1 - 1 + n)
        hi = maximum_filter1d(seg, n, origin=origin, mode="nearest")[: k1 - k0]
        lo = minimum_filter1d(seg, n, origin=origin, mode="nearest")[: k1 - k0]
        csum = sums.upto(k0, k1 - 1 + n)
        k = np.arange(k0, k1)
        mean = (csum(k + n) - csum(k)) / n
        bad = np.flatnonzero(~((hi - lo) <= tolerance * np.abs(mean)))
        if bad.size:
            last_bad = k0 + int(bad[-1])
    return float(t_at(last_bad + 1)) if last_bad + 1 < n_windows else float("nan")
