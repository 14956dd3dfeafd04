"""Peak-hold channels: the local maxima of |observable| located on the dense output of the two
steps around them, so that peaks depend neither on the output rate nor on where steps end."""

from __future__ import annotations

import numpy as np

from .._jit import njit
from .buffers import copy_into
from .contact_log import log_peak
from .contract import rhs
from .dopri import dense_state
from .layout import PTR_BASE, PTR_NEXT, ST_FN_MAX, ST_PEAKS, ST_PEAKS_LOST, ST_RHS

# A candidate peak is located when the parabola through the three step points promises more
# than this relative excess over the largest of them.
PEAK_EXCESS = 1e-6
# Parabola-vertex evaluations per channel at most (each one a point every channel then shares).
PEAK_REFINE = 2
# Slots of the previous-step memory ``pk_s`` (its dense output lives in pk_y, pk_K, pk_mode).
PK_T0, PK_H, PK_THETA, PK_HAVE = 0, 1, 2, 3
PK_VS = 4  # + n_peak: channel values at the step start; + 2 n_peak: at its end


@njit(cache=True, borrowed=True, error_model="numpy")
def record_peak(
    peak_obs: np.ndarray, i_force: int, ch_force: np.ndarray, ch_secondary: np.ndarray, j: int,
    t_pk: float, v: float, out_peak: np.ndarray, peak: np.ndarray, ptr: np.ndarray, dt_out: float,
    stats: np.ndarray, clog: np.ndarray, cstate: np.ndarray,
) -> None:
    """Put a located peak into the peak-hold sample whose interval (t_{k−1}, t_k] holds it, and
    into the contact log."""
    k = int(np.ceil(t_pk / dt_out - 1e-9))
    if k < ptr[PTR_NEXT]:
        row = k - ptr[PTR_BASE]
        if row < 0:
            stats[ST_PEAKS_LOST] += 1.0  # the driver keeps enough rows back for this not to be
        elif v > out_peak[row, j]:
            out_peak[row, j] = v
    elif v > peak[j]:
        peak[j] = v
    if peak_obs[j] == i_force and v > stats[ST_FN_MAX]:
        stats[ST_FN_MAX] = v
    for ch in range(ch_force.size):
        if peak_obs[j] == ch_force[ch]:
            log_peak(ch, t_pk, v, False, ptr, clog, cstate)
        elif peak_obs[j] == ch_secondary[ch]:
            log_peak(ch, t_pk, v, True, ptr, clog, cstate)


@njit(cache=True, borrowed=True, error_model="numpy")
def _vertex(t0: float, v0: float, t1: float, v1: float, t2: float, v2: float) -> tuple[float, float]:
    """Vertex (time, height) of the parabola through three points; (t1, v1) if it is not a
    maximum inside [t0, t2]."""
    d1 = (v1 - v0) / (t1 - t0) if t1 > t0 else 0.0
    d2 = (v2 - v1) / (t2 - t1) if t2 > t1 else 0.0
    curv = (d2 - d1) / (t2 - t0) if t2 > t0 else 0.0
    if curv >= 0.0:
        return t1, v1
    t_v = 0.5 * (t0 + t1) - d1 / (2.0 * curv)
    if not (t0 <= t_v <= t2):
        return t1, v1
    return t_v, v1 + (t_v - t1) * (d1 + curv * (t_v - t0))


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def _rises_then_falls(n_peak: int, j: int, v_start: np.ndarray, v_end: np.ndarray, pk_s: np.ndarray) -> bool:
    """Channel j rose over the previous step and falls over this one: a maximum in between."""
    va = pk_s[PK_VS + j]
    vb = pk_s[PK_VS + n_peak + j]
    return vb >= va and v_end[j] <= v_start[j] and (vb > va or v_start[j] > v_end[j])


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def peak_candidate(n_peak: int, v_start: np.ndarray, v_end: np.ndarray, pk_s: np.ndarray) -> bool:
    """Whether any channel has a maximum at the junction (the cheap test before the search)."""
    if pk_s[PK_HAVE] == 0.0:
        return False
    for j in range(n_peak):
        if _rises_then_falls(n_peak, j, v_start, v_end, pk_s):
            return True
    return False


@njit(cache=True, borrowed=True, error_model="numpy")
def _worth_locating(
    n_peak: int, j: int, t: float, h: float, theta_end: float, v_start: np.ndarray,
    v_end: np.ndarray, pk_s: np.ndarray,
) -> bool:
    """Channel j peaks at the junction and the parabola through the three step points promises
    more than ``PEAK_EXCESS`` over the largest of them."""
    if not _rises_then_falls(n_peak, j, v_start, v_end, pk_s):
        return False
    vb = max(pk_s[PK_VS + n_peak + j], v_start[j])
    if vb <= 0.0:
        return False
    _, v_v = _vertex(pk_s[PK_T0], pk_s[PK_VS + j], t, vb, t + theta_end * h, v_end[j])
    return v_v - vb > PEAK_EXCESS * vb


@njit(cache=True, borrowed=True, error_model="numpy")
def locate_peaks(
    model, peak_obs: np.ndarray, i_force: int, ch_force: np.ndarray, ch_secondary: np.ndarray,
    t: float, h: float, theta_end: float, y: np.ndarray, K: np.ndarray, mode: np.ndarray,
    p: np.ndarray, v_start: np.ndarray, v_end: np.ndarray, pk_y: np.ndarray, pk_K: np.ndarray,
    pk_mode: np.ndarray, pk_s: np.ndarray, out_peak: np.ndarray, peak: np.ndarray, ptr: np.ndarray,
    dt_out: float, ys: np.ndarray, dys: np.ndarray, os: np.ndarray, work: np.ndarray,
    stats: np.ndarray, tq: np.ndarray, vq: np.ndarray, clog: np.ndarray, cstate: np.ndarray,
) -> None:
    """Locate the local maxima of the peak channels at the junction of the previous and this step.

    A channel that rose over the previous step and falls over this one peaks inside the two
    steps. Its points are the step ends (the junction twice, in each step's own mode); while the
    parabola through its largest point and that point's neighbours promises more than
    ``PEAK_EXCESS``, the model is evaluated on the dense output at the vertex (at most
    ``PEAK_REFINE`` times). Every point evaluated holds all channels and serves the channels
    after it, so channels that peak together share their evaluations. Every value recorded is
    one the model takes, so a peak is never overstated. (A step in contact spans at most a tenth
    of the local contact period, the step cap, so three points and two vertex refinements
    resolve a pulse to well below 10⁻⁴.)
    """
    if pk_s[PK_HAVE] == 0.0:
        return
    ta = pk_s[PK_T0]
    ha = pk_s[PK_H]
    tb = t
    # Points 0 … 3: previous step start, the junction in the previous step's mode, the junction
    # in this step's mode, this step's end; evaluated vertices follow.
    tq[0] = ta
    tq[1] = tb
    tq[2] = tb
    tq[3] = t + theta_end * h
    for jj in range(peak_obs.size):
        vq[0, jj] = pk_s[PK_VS + jj]
        vq[1, jj] = pk_s[PK_VS + peak_obs.size + jj]
        vq[2, jj] = v_start[jj]
        vq[3, jj] = v_end[jj]
    n_pts = 4
    located = False
    for j in range(peak_obs.size):
        if not _worth_locating(peak_obs.size, j, t, h, theta_end, v_start, v_end, pk_s):
            continue
        located = True
        i_best = 0
        for i in range(n_pts):
            if vq[i, j] > vq[i_best, j]:
                i_best = i
        best_v = vq[i_best, j]
        best_t = tq[i_best]
        for _ in range(PEAK_REFINE):
            lo = -1
            hi = -1
            for i in range(n_pts):
                if tq[i] < best_t and (lo < 0 or tq[i] > tq[lo]):
                    lo = i
                if tq[i] > best_t and (hi < 0 or tq[i] < tq[hi]):
                    hi = i
            if lo < 0 or hi < 0 or n_pts >= tq.size:
                break
            t_v, v_v = _vertex(tq[lo], vq[lo, j], best_t, best_v, tq[hi], vq[hi, j])
            if v_v - best_v <= PEAK_EXCESS * best_v:
                break
            if t_v < tb or (t_v == tb and i_best == 1):
                dense_state(model, pk_y, pk_K, ha, (t_v - ta) / ha, ys)
                rhs(model, t_v, ys, pk_mode, p, dys, os, work)
            else:
                dense_state(model, y, K, h, (t_v - tb) / h, ys)
                rhs(model, t_v, ys, mode, p, dys, os, work)
            stats[ST_RHS] += 1.0
            tq[n_pts] = t_v
            for jj in range(peak_obs.size):
                vq[n_pts, jj] = abs(os[peak_obs[jj]])
            n_pts += 1
            if vq[n_pts - 1, j] <= best_v:
                break
            i_best = n_pts - 1
            best_v = vq[i_best, j]
            best_t = t_v
        record_peak(
            peak_obs, i_force, ch_force, ch_secondary, j, best_t, best_v, out_peak, peak, ptr,
            dt_out, stats, clog, cstate,
        )
    if located:
        stats[ST_PEAKS] += 1.0


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def remember_step(
    n_peak: int, t: float, h: float, theta_end: float, y: np.ndarray, K: np.ndarray,
    mode: np.ndarray, v_start: np.ndarray, v_end: np.ndarray, pk_y: np.ndarray, pk_K: np.ndarray,
    pk_mode: np.ndarray, pk_s: np.ndarray,
) -> None:
    copy_into(pk_y, y)  # the stages are not copied: the integrator swaps its K with pk_K
    copy_into(pk_mode, mode)
    pk_s[PK_T0] = t
    pk_s[PK_H] = h
    pk_s[PK_THETA] = theta_end
    pk_s[PK_HAVE] = 1.0
    for j in range(n_peak):
        pk_s[PK_VS + j] = v_start[j]
        pk_s[PK_VS + n_peak + j] = v_end[j]
