"""Compiled Dormand-Prince 5(4) integrator with dense output and event location.

The whole loop runs inside Numba: no Python call per step (the paper's "RK4(5)" is this pair,
Dormand & Prince 1980, as in MATLAB ``ode45`` and SciPy ``RK45``). Features:

* FSAL, PI step-size control (Gustafsson 1991, as in Hairer & Wanner's DOPRI5), a cap on the
  step while in contact tied to the local contact period;
* Shampine's (1986) fourth-order continuous extension for output and event location;
* events located by the Illinois variant of regula falsi on the dense output; the mode is
  changed at the event and the step restarts from there (the FSAL derivative is recomputed);
* output resampled at a fixed rate from the dense output, with peak-hold channels that record
  the largest |value| over every accepted step between two samples;
* counters of accepted and rejected steps, right-hand-side calls and events.

``integrate`` advances from ``t`` to ``t_stop`` and can be called again to continue (the
Python driver does so in segments to move a progress bar).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from .events import apply_event, contact_consistency, event_values, settle_modes
from .layout import (
    N_EVENT,
    N_OBS,
    N_PEAK,
    N_WORK,
    O_FN,
    O_IN_CONTACT,
    O_IN_RC,
    O_TCONTACT,
    O_VALID,
    P_F_STOP,
    P_STOP_INVALID,
    PEAK_OBS,
    ST_ACC,
    ST_EVENTS,
    ST_FN_MAX,
    ST_NAC,
    ST_NRC,
    ST_REJ,
    ST_RHS,
    ST_STATUS,
    ST_T_AC,
    ST_T_CONTACT,
    ST_T_INVALID,
    ST_T_RC,
    STATUS_FORCE,
    STATUS_INVALID,
    STATUS_MAX_STEPS,
    STATUS_NAN,
    STATUS_RUNNING,
    STATUS_UNDERFLOW,
    SV_FRAC,
    SV_HMAX_CONTACT,
    SV_HMAX_FREE,
    SV_HMIN,
    SV_MAX_STEPS,
    SV_OUT_DT,
    SV_RTOL,
    SV_VSTICK,
)
from .rhs import evaluate

# Dormand & Prince (1980), RK5(4)7M: nodes, coefficients, fifth-order weights and the error
# weights b − b̂.
DP_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
DP_A = np.array([
    [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [1 / 5, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3 / 40, 9 / 40, 0.0, 0.0, 0.0, 0.0],
    [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0, 0.0],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0, 0.0],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0.0],
    [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
])
DP_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0])
DP_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
# Shampine (1986) continuous extension: y(t + θh) = y + h Σ_i K_i Σ_j P_ij θ^(j+1).
DP_P = np.array([
    [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
    [0.0, 0.0, 0.0, 0.0],
    [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
    [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
    [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
    [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
    [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
])

SAFETY = 0.9
FAC_MIN = 0.2
FAC_MAX = 10.0
PI_ALPHA = 0.7 / 5.0
PI_BETA = 0.4 / 5.0
EVENT_XTOL = 1e-11


@njit(cache=True, error_model="numpy")
def dense_state(y0: np.ndarray, K: np.ndarray, h: float, theta: float, out: np.ndarray) -> None:
    """Shampine's interpolant at t0 + θh into ``out``."""
    t1 = theta
    t2 = theta * theta
    t3 = t2 * theta
    t4 = t3 * theta
    n = y0.size
    for i in range(n):
        s = 0.0
        for k in range(7):
            q = DP_P[k, 0] * t1 + DP_P[k, 1] * t2 + DP_P[k, 2] * t3 + DP_P[k, 3] * t4
            if q != 0.0:
                s += K[k, i] * q
        out[i] = y0[i] + h * s


@njit(cache=True, error_model="numpy")
def rk_step(
    t: float, y: np.ndarray, f: np.ndarray, h: float, mode: np.ndarray, p: np.ndarray,
    K: np.ndarray, ytmp: np.ndarray, ynew: np.ndarray, o: np.ndarray, work: np.ndarray,
) -> None:
    """One DP5 step: stages in K (K[0] = f), the fifth-order solution in ``ynew``.

    The last stage is evaluated at (t + h, ynew), so ``K[6]`` is the FSAL derivative and ``o``
    holds the observables at the new point.
    """
    n = y.size
    K[0, :] = f
    for s in range(1, 7):
        for i in range(n):
            acc = 0.0
            for j in range(s):
                a = DP_A[s, j]
                if a != 0.0:
                    acc += a * K[j, i]
            ytmp[i] = y[i] + h * acc
        if s == 6:
            ynew[:] = ytmp
        evaluate(t + DP_C[s] * h, ytmp, mode, p, K[s], o, work)


@njit(cache=True, error_model="numpy")
def error_norm(
    K: np.ndarray, h: float, y: np.ndarray, ynew: np.ndarray, atol: np.ndarray, rtol: float,
    n_err: int,
) -> float:
    """RMS norm of the embedded error estimate over the error-controlled states."""
    acc = 0.0
    for i in range(n_err):
        e = 0.0
        for k in range(7):
            if DP_E[k] != 0.0:
                e += DP_E[k] * K[k, i]
        e *= h
        sc = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
        acc += (e / sc) ** 2
    return np.sqrt(acc / n_err)


@njit(cache=True, error_model="numpy")
def _write_outputs(
    t0: float, t1: float, h: float, y: np.ndarray, K: np.ndarray, mode: np.ndarray,
    p: np.ndarray, out_y: np.ndarray, out_o: np.ndarray, out_mode: np.ndarray,
    out_peak: np.ndarray, peak: np.ndarray, ptr: np.ndarray, dt_out: float,
    ys: np.ndarray, dys: np.ndarray, os: np.ndarray, work: np.ndarray, stats: np.ndarray,
    include_end: bool,
) -> None:
    """Fill the output samples that fall in (t0, t1] (or [t0, t1) when not ``include_end``)."""
    n_out = out_y.shape[0]
    while ptr[0] < n_out:
        ts = ptr[0] * dt_out
        if ts > t1 or (not include_end and ts >= t1):
            break
        theta = (ts - t0) / h if h > 0.0 else 0.0
        dense_state(y, K, h, theta, ys)
        evaluate(ts, ys, mode, p, dys, os, work)
        stats[ST_RHS] += 1.0
        k = ptr[0]
        out_y[k, :] = ys
        out_o[k, :] = os
        for j in range(mode.size):
            out_mode[k, j] = mode[j]
        for j in range(N_PEAK):
            v = abs(os[PEAK_OBS[j]])
            out_peak[k, j] = max(peak[j], v)
            peak[j] = 0.0
        ptr[0] += 1


@njit(cache=True, error_model="numpy")
def _locate(
    ev: int, t: float, h: float, y: np.ndarray, K: np.ndarray, mode: np.ndarray, p: np.ndarray,
    g_lo: float, g_hi: float, ys: np.ndarray, dys: np.ndarray, os: np.ndarray, gs: np.ndarray,
    work: np.ndarray, stats: np.ndarray,
) -> float:
    """θ ∈ (0, 1] just past the first zero of event ``ev`` (Illinois regula falsi)."""
    a = 0.0
    b = 1.0
    fa = g_lo
    fb = g_hi
    side = 0
    tol = EVENT_XTOL * max(1.0, abs(t)) / max(h, 1e-300)
    for _ in range(100):
        if b - a <= tol:
            break
        c = b - fb * (b - a) / (fb - fa) if fb != fa else 0.5 * (a + b)
        if not (a < c < b):
            c = 0.5 * (a + b)
        dense_state(y, K, h, c, ys)
        evaluate(t + c * h, ys, mode, p, dys, os, work)
        stats[ST_RHS] += 1.0
        event_values(ys, mode, p, os, gs)
        fc = gs[ev]
        if fc > 0.0:
            a = c
            fa = fc
            if side == -1:
                fb *= 0.5
            side = -1
        else:
            b = c
            fb = fc
            if side == 1:
                fa *= 0.5
            side = 1
    return b


@njit(cache=True, error_model="numpy")
def _switch(ev: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, f: np.ndarray,
            o_cur: np.ndarray, g_cur: np.ndarray, work: np.ndarray, sv: np.ndarray,
            stats: np.ndarray) -> None:
    """Apply event ``ev`` at (t, y), then refresh the derivative, observables and events."""
    apply_event(ev, t, y, mode, p, f, o_cur, work, sv[SV_VSTICK], stats, ST_NRC, ST_NAC, ST_T_RC,
                ST_T_AC)
    evaluate(t, y, mode, p, f, o_cur, work)
    stats[ST_RHS] += 1.0
    stats[ST_EVENTS] += 1.0
    event_values(y, mode, p, o_cur, g_cur)


@njit(cache=True, error_model="numpy")
def integrate(
    t: float, t_stop: float, y: np.ndarray, f: np.ndarray, mode: np.ndarray, p: np.ndarray,
    atol: np.ndarray, sv: np.ndarray, n_err: int, h_state: np.ndarray, stats: np.ndarray,
    out_y: np.ndarray, out_o: np.ndarray, out_mode: np.ndarray, out_peak: np.ndarray,
    ptr: np.ndarray, peak: np.ndarray, o_cur: np.ndarray, g_cur: np.ndarray,
) -> float:
    """Advance (t, y, f, mode) to ``t_stop`` in place; returns the time reached.

    ``h_state`` = [proposed step, previous error norm]; ``o_cur`` and ``g_cur`` hold the
    observables and event values at (t, y). ``stats[ST_STATUS]`` ≠ 0 ends the run early.
    """
    n = y.size
    K = np.empty((7, n))
    ytmp = np.empty(n)
    ynew = np.empty(n)
    ys = np.empty(n)
    dys = np.empty(n)
    o_new = np.empty(N_OBS)
    os = np.empty(N_OBS)
    g_new = np.empty(N_EVENT)
    g_start = np.empty(N_EVENT)
    gs = np.empty(N_EVENT)
    work = np.zeros(N_WORK)
    rtol = sv[SV_RTOL]
    h_min = sv[SV_HMIN]
    dt_out = sv[SV_OUT_DT]
    max_steps = sv[SV_MAX_STEPS]
    f_stop = p[P_F_STOP]
    h = h_state[0]
    err_old = h_state[1]
    rejected_last = False

    while t < t_stop:
        if stats[ST_ACC] + stats[ST_REJ] >= max_steps:
            stats[ST_STATUS] = STATUS_MAX_STEPS
            break
        # Step cap: a fraction of the local contact period while in contact.
        h_max = sv[SV_HMAX_FREE]
        if o_cur[O_IN_CONTACT] > 0.0:
            h_max = sv[SV_HMAX_CONTACT]
            if o_cur[O_TCONTACT] > 0.0:
                h_max = min(h_max, sv[SV_FRAC] * 2.0 * np.pi * np.sqrt(o_cur[O_TCONTACT]))
        h = min(h, h_max)
        last = False
        if t + h >= t_stop:
            h = t_stop - t
            last = True
        if h < h_min:
            stats[ST_STATUS] = STATUS_UNDERFLOW
            break

        rk_step(t, y, f, h, mode, p, K, ytmp, ynew, o_new, work)
        stats[ST_RHS] += 6.0
        err = error_norm(K, h, y, ynew, atol, rtol, n_err)
        if not np.isfinite(err):
            stats[ST_REJ] += 1.0
            h *= 0.25
            rejected_last = True
            if h < h_min:
                stats[ST_STATUS] = STATUS_NAN
                break
            continue
        if err > 1.0:
            stats[ST_REJ] += 1.0
            fac = max(FAC_MIN, SAFETY * err ** (-PI_ALPHA))
            h *= min(1.0, fac)
            rejected_last = True
            continue

        # Accepted. Look for events between t and t + h.
        event_values(ynew, mode, p, o_new, g_new)
        first = -1
        theta_first = 2.0
        for k in range(N_EVENT):
            if g_cur[k] > 0.0 and g_new[k] <= 0.0:
                th = _locate(k, t, h, y, K, mode, p, g_cur[k], g_new[k], ys, dys, os, gs, work,
                             stats)
                if th < theta_first:
                    theta_first = th
                    first = k
        stats[ST_ACC] += 1.0
        if first >= 0:
            g_start[:] = g_cur
            t_ev = t + theta_first * h
            _write_outputs(t, t_ev, h, y, K, mode, p, out_y, out_o, out_mode, out_peak, peak,
                           ptr, dt_out, ys, dys, os, work, stats, False)
            dense_state(y, K, h, theta_first, ys)
            dt = t_ev - t
            t = t_ev
            y[:] = ys
            _switch(first, t, y, mode, p, f, o_cur, g_cur, work, sv, stats)
            # Events at the same instant (both ABs of a symmetric rotor, say): after the first
            # switch their functions are already past zero and would never be seen crossing,
            # so switch them here too. A coupled change the first switch caused is settled
            # inside apply_event; what is still past zero had crossed within this step.
            for k in range(N_EVENT):
                if k != first and g_start[k] > 0.0 and g_cur[k] <= 0.0:
                    _switch(k, t, y, mode, p, f, o_cur, g_cur, work, sv, stats)
            err_old = 1.0
        else:
            _write_outputs(t, t + h, h, y, K, mode, p, out_y, out_o, out_mode, out_peak, peak,
                           ptr, dt_out, ys, dys, os, work, stats, True)
            dt = h
            t = t_stop if last else t + h
            y[:] = ynew
            f[:] = K[6]
            o_cur[:] = o_new
            if contact_consistency(y, mode, p, o_cur):
                settle_modes(t, y, mode, p, f, o_cur, work)
                evaluate(t, y, mode, p, f, o_cur, work)
            event_values(y, mode, p, o_cur, g_cur)
            # PI step-size control.
            e = max(err, 1e-10)
            fac = SAFETY * e ** (-PI_ALPHA) * err_old**PI_BETA
            fac = min(FAC_MAX, max(FAC_MIN, fac))
            if rejected_last:
                fac = min(1.0, fac)
            if not last:
                h *= fac
            err_old = max(err, 1e-4)
        rejected_last = False

        # Run-time bookkeeping and stop rules.
        for j in range(N_PEAK):
            v = abs(o_cur[PEAK_OBS[j]])
            if v > peak[j]:
                peak[j] = v
        if o_cur[O_FN] > stats[ST_FN_MAX]:
            stats[ST_FN_MAX] = o_cur[O_FN]
        if o_cur[O_VALID] == 0.0:
            stats[ST_T_INVALID] += dt
            if p[P_STOP_INVALID] == 1.0:
                stats[ST_STATUS] = STATUS_INVALID
                break
        if o_cur[O_IN_RC] > 0.0:
            stats[ST_T_CONTACT] += dt
        if o_cur[O_FN] > f_stop:
            stats[ST_STATUS] = STATUS_FORCE
            break

    if stats[ST_STATUS] == STATUS_RUNNING and t >= t_stop:
        # Close the segment with the sample at t_stop, if it falls on the output grid.
        K[:, :] = 0.0
        _write_outputs(t, t, 1.0, y, K, mode, p, out_y, out_o, out_mode, out_peak, peak, ptr,
                       dt_out, ys, dys, os, work, stats, True)
    h_state[0] = h
    h_state[1] = err_old
    return t

