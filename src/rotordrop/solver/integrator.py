"""Compiled Dormand-Prince 5(4) integrator with dense output and event location.

The whole loop runs inside Numba: no Python call per step (the paper's "RK4(5)" is this pair,
Dormand & Prince 1980, as in MATLAB ``ode45`` and SciPy ``RK45``). Features:

* FSAL, PI step-size control (Gustafsson 1991, as in Hairer & Wanner's DOPRI5), a cap on the
  step while in contact tied to the local contact period;
* Shampine's (1986) fourth-order continuous extension for output and event location;
* events located by the Illinois variant of regula falsi on the dense output; the mode is
  changed at the event and the step restarts from there (the FSAL derivative is recomputed);
* contact events armed at g = 0 as well as g > 0 (a lift-off located exactly at r = c must not
  hide the next touchdown), a grazing double crossing inside one step found from the cubic
  Hermite estimate of the contact function, and every contact flag checked against the
  geometry after each step (a disagreement is switched through the ordinary event and counted
  as a repair), so no contact state contradicts the geometry; likewise a friction interface
  whose slip runs against its assumed direction (or whose stick bound is exceeded) after its
  function was already at or below zero is switched by its ordinary event;
* output resampled at a fixed rate from the dense output, with peak-hold channels that record
  the largest |value| between two samples; a local maximum of a channel is located on the dense
  output of the two steps around it (Brent), so peaks depend neither on the output rate nor on
  where steps end;
* counters of accepted and rejected steps, right-hand-side calls, events, repairs and peaks.

``integrate`` advances from ``t`` until it has passed ``t_return`` and can be called again to
continue: the return points (progress, the whirl check) are not step ends, only ``t_final``
is, so the numbers do not depend on how often the driver looks.

The integrator knows no model: it takes one (a :class:`~.contract.ModelTag`) and its
:class:`~.contract.Wiring`, and is compiled once per model (see :mod:`.contract`).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .._jit import njit
from .buffers import copy_into, copy_rows_into
from .contact_log import log_contacts
from .contract import (
    R_FORCE,
    R_IN_CONTACT,
    R_IN_TIMED_CONTACT,
    R_PERIOD,
    apply_event,
    event_rates,
    event_scales,
    events,
    rhs,
    settle,
    turn_slip,
    wiring_of,
)
from .dopri import FSAL, N_ROWS, dense_state, error_norm, rk_step
from .layout import (
    PTR_BASE,
    PTR_LOG_BASE,
    PTR_LOG_NEXT,
    PTR_NEXT,
    PTR_RESERVE,
    PTR_TOTAL,
    ST_ACC,
    ST_EVENTS,
    ST_FN_MAX,
    ST_GRAZING,
    ST_REJ,
    ST_REPAIRS,
    ST_RHS,
    ST_SLIP_REPAIRS,
    ST_STATUS,
    ST_T_CONTACT,
    ST_T_INVALID,
    STATUS_FLOOR,
    STATUS_FORCE,
    STATUS_INVALID,
    STATUS_MAX_STEPS,
    STATUS_NAN,
    STATUS_OUTPUT,
    STATUS_RUNNING,
    STATUS_UNDERFLOW,
    SV_ERR_TAIL0,
    SV_ERR_TAIL1,
    SV_F_STOP,
    SV_FLOOR,
    SV_FLOOR_STATE,
    SV_FRAC,
    SV_FRAME,
    SV_HMAX_CONTACT,
    SV_HMAX_FREE,
    SV_HMIN,
    SV_MAX_STEPS,
    SV_N_ERR,
    SV_OUT_DT,
    SV_RTOL,
    SV_STOP_INVALID,
    SV_VSTICK,
)
from .locate import grazing_crossing, locate_event
from .peaks import PEAK_REFINE, locate_peaks, peak_candidate, remember_step

SAFETY = 0.9
FAC_MIN = 0.2
FAC_MAX = 10.0
PI_ALPHA = 0.7 / 5.0
PI_BETA = 0.4 / 5.0
# A grazing check refines a contact function inside a step when its Hermite estimate comes
# within this fraction of the clearance (or axial gap) of zero.
GRAZING_MARGIN = 1e-3


class State(NamedTuple):
    """The integration state the kernel advances in place: state vector, its derivative, the
    mode, the observables and event values at (t, y), the model's scratch space, and the step
    control's memory [proposed step, previous error norm, 1 if the last attempt was rejected]."""

    y: np.ndarray
    f: np.ndarray
    mode: np.ndarray
    o: np.ndarray
    g: np.ndarray
    work: np.ndarray
    h: np.ndarray


class Output(NamedTuple):
    """The bounded output buffers (samples of state, observables, mode and peak-hold channels),
    the running peak-hold values, the buffer pointers (``layout.PTR_*``), the contact log and
    the log's per-channel state."""

    y: np.ndarray
    o: np.ndarray
    mode: np.ndarray
    peak: np.ndarray
    hold: np.ndarray
    ptr: np.ndarray
    log: np.ndarray
    log_state: np.ndarray


class PeakMemory(NamedTuple):
    """The last accepted step (its start, stages, mode and channel values) for the peak search."""

    y: np.ndarray
    K: np.ndarray
    mode: np.ndarray
    s: np.ndarray


def peak_memory(n_state: int, mode: np.ndarray, n_peak: int) -> PeakMemory:
    """An empty memory of the last accepted step for a state of ``n_state`` values."""
    return PeakMemory(np.zeros(n_state), np.zeros((N_ROWS, n_state)), np.zeros_like(mode),
                      np.zeros(4 + 2 * n_peak))


@njit(cache=True, borrowed=True, error_model="numpy")
def _write_outputs(
    model, peak_obs: np.ndarray, t0: float, t1: float, h: float, y: np.ndarray, K: np.ndarray,
    mode: np.ndarray, p: np.ndarray, out_y: np.ndarray, out_o: np.ndarray, out_mode: np.ndarray,
    out_peak: np.ndarray, peak: np.ndarray, ptr: np.ndarray, dt_out: float, ys: np.ndarray,
    dys: np.ndarray, os: np.ndarray, work: np.ndarray, stats: np.ndarray, include_end: bool,
) -> None:
    """Fill the output samples that fall in (t0, t1] (or [t0, t1) when not ``include_end``).

    Sample k (global) goes to buffer row k − ptr[PTR_BASE]; the driver empties the buffer
    before it can fill (the kernel returns when fewer than ``ptr[PTR_RESERVE]`` rows are
    free), so a full buffer here is a defect, reported as the run's status, never a lost row.
    """
    cap = out_y.shape[0]
    while ptr[PTR_NEXT] < ptr[PTR_TOTAL]:
        ts = ptr[PTR_NEXT] * dt_out
        if ts > t1 or (not include_end and ts >= t1):
            break
        k = ptr[PTR_NEXT] - ptr[PTR_BASE]
        if k >= cap:
            stats[ST_STATUS] = STATUS_OUTPUT
            break
        theta = (ts - t0) / h if h > 0.0 else 0.0
        dense_state(model, y, K, h, theta, ys)
        rhs(model, ts, ys, mode, p, dys, os, work)
        stats[ST_RHS] += 1.0
        copy_into(out_y[k], ys)
        copy_into(out_o[k], os)
        for j in range(mode.size):
            out_mode[k, j] = mode[j]
        for j in range(peak_obs.size):
            v = abs(os[peak_obs[j]])
            out_peak[k, j] = max(peak[j], v)
            peak[j] = 0.0
        ptr[PTR_NEXT] += 1


@njit(cache=True, borrowed=True, error_model="numpy")
def _switch(
    model, ev: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, f: np.ndarray,
    o_cur: np.ndarray, g_cur: np.ndarray, work: np.ndarray, sv: np.ndarray, stats: np.ndarray,
) -> None:
    """Apply event ``ev`` at (t, y), then refresh the derivative, observables and events."""
    apply_event(model, ev, t, y, mode, p, f, o_cur, work, sv[SV_VSTICK], stats)
    rhs(model, t, y, mode, p, f, o_cur, work)
    stats[ST_RHS] += 1.0
    stats[ST_EVENTS] += 1.0
    events(model, y, mode, p, o_cur, g_cur)


@njit(cache=True, borrowed=True, error_model="numpy")
def _repair_contacts(
    model, contact_events: np.ndarray, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray,
    f: np.ndarray, o_cur: np.ndarray, g_cur: np.ndarray, work: np.ndarray, sv: np.ndarray,
    stats: np.ndarray,
) -> None:
    """Switch every contact flag that the geometry contradicts (its function below zero).

    The located events keep flags right; this catches what a crossing test cannot see (a
    function that was already on the wrong side), through the ordinary event so that onsets
    are counted and friction starts in the right state."""
    for _ in range(4):
        changed = False
        for k in contact_events:
            if g_cur[k] < 0.0:
                _switch(model, k, t, y, mode, p, f, o_cur, g_cur, work, sv, stats)
                stats[ST_REPAIRS] += 1.0
                changed = True
        if not changed:
            return


@njit(cache=True, borrowed=True, error_model="numpy")
def _repair_slips(
    model, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, f: np.ndarray,
    o_cur: np.ndarray, g_cur: np.ndarray, g_start: np.ndarray, scale: np.ndarray, work: np.ndarray,
    sv: np.ndarray, stats: np.ndarray,
) -> None:
    """Apply the event of every friction interface whose function started a step at or below
    zero and went further below it: a slip running against its assumed direction, or a stick
    whose bound is exceeded, that no crossing can reveal any more (a slip direction chosen at a
    release can turn out wrong once the coupled interfaces move). A slip faster than the stick
    velocity is turned to its actual direction; anything slower goes through the ordinary event
    (stick, or turn), so its friction dissipates again."""
    for k in range(g_cur.size):
        if scale[k] == 0.0 and g_start[k] <= 0.0 and g_cur[k] < g_start[k]:
            if turn_slip(model, k, t, y, mode, p, f, o_cur, work, sv[SV_VSTICK]):
                rhs(model, t, y, mode, p, f, o_cur, work)
                stats[ST_RHS] += 1.0
                events(model, y, mode, p, o_cur, g_cur)
            else:
                _switch(model, k, t, y, mode, p, f, o_cur, g_cur, work, sv, stats)
            stats[ST_SLIP_REPAIRS] += 1.0


class Scratch(NamedTuple):
    """The loop's working arrays, made once per ``integrate`` call: the stages, the states,
    observables and event values at trial points, and the peak search's samples."""

    K: np.ndarray
    K0: np.ndarray  # zeros: the stages of the zero-length step that closes a run
    ytmp: np.ndarray
    ynew: np.ndarray
    ys: np.ndarray
    dys: np.ndarray
    yq: np.ndarray
    dyq: np.ndarray
    o_new: np.ndarray
    os: np.ndarray
    oq: np.ndarray
    g_new: np.ndarray
    g_start: np.ndarray
    gs: np.ndarray
    gd_cur: np.ndarray
    gd_new: np.ndarray
    scale: np.ndarray
    v_start: np.ndarray
    v_end: np.ndarray
    v_loc: np.ndarray
    tq: np.ndarray
    vq: np.ndarray
    yf: np.ndarray  # a stage's point in the inertial frame (rotating steps)


@njit(cache=True, error_model="numpy")
def integrate(
    model, t: float, t_return: float, t_final: float, st: State, p: np.ndarray, atol: np.ndarray,
    sv: np.ndarray, stats: np.ndarray, out: Output, mem: PeakMemory,
) -> float:
    """Advance (t, y, f, mode) in place until t ≥ ``t_return``; returns the time reached.

    Steps end where the error control puts them and at ``t_final`` only.
    ``stats[ST_STATUS]`` ≠ 0 ends the run early. This makes the loop's working arrays; the
    loop itself (``_advance``) counts no references (see ``_jit.njit``).
    """
    n = st.y.size
    n_o = st.o.size
    n_g = st.g.size
    n_peak = wiring_of(model).peak_obs.size
    n_q = 4 + PEAK_REFINE * n_peak
    sc = Scratch(
        np.empty((N_ROWS, n)), np.zeros((N_ROWS, n)), np.empty(n), np.empty(n), np.empty(n), np.empty(n),
        np.empty(n), np.empty(n),
        # zeros: a model leaves the observables it lacks untouched
        np.zeros(n_o), np.zeros(n_o), np.zeros(n_o),
        np.empty(n_g), np.empty(n_g), np.empty(n_g), np.empty(n_g), np.empty(n_g), np.empty(n_g),
        np.empty(n_peak), np.empty(n_peak), np.empty(n_peak), np.empty(n_q),
        np.empty((n_q, n_peak)), np.empty(n),
    )
    return _advance(model, t, t_return, t_final, st, p, atol, sv, stats, out, mem, sc)


@njit(cache=True, error_model="numpy", borrowed=True)
def _advance(
    model, t: float, t_return: float, t_final: float, st: State, p: np.ndarray, atol: np.ndarray,
    sv: np.ndarray, stats: np.ndarray, out: Output, mem: PeakMemory, sc: Scratch,
) -> float:
    """``integrate``'s loop. ``h_state`` = [proposed step, previous error norm, 1 if the last
    attempt was rejected]; ``o_cur`` and ``g_cur`` hold the observables and event values at
    (t, y); ``pk_*`` remember the last accepted step for the peak search."""
    y = st.y
    f = st.f
    mode = st.mode
    o_cur = st.o
    g_cur = st.g
    work = st.work
    h_state = st.h
    out_y = out.y
    out_o = out.o
    out_mode = out.mode
    out_peak = out.peak
    peak = out.hold
    ptr = out.ptr
    clog = out.log
    cstate = out.log_state
    pk_y = mem.y
    pk_K = mem.K
    pk_mode = mem.mode
    pk_s = mem.s
    w = wiring_of(model)
    n_err = int(sv[SV_N_ERR])
    tail0 = int(sv[SV_ERR_TAIL0])
    tail1 = int(sv[SV_ERR_TAIL1])
    n_peak = w.peak_obs.size
    peak_obs = w.peak_obs
    i_period = w.reads[R_PERIOD]
    i_in_contact = w.reads[R_IN_CONTACT]
    i_timed = w.reads[R_IN_TIMED_CONTACT]
    i_force = w.reads[R_FORCE]
    ch_slot = w.channel_slot
    ch_force = w.channel_force
    ch_secondary = w.channel_secondary
    ch_onset = w.channel_onset_stat
    contact_events = w.contact_events
    valid_obs = w.valid_obs
    valid_stat = w.valid_stat
    room = 2 * ch_slot.size + 2  # layout.log_room
    K = sc.K
    ytmp = sc.ytmp
    ynew = sc.ynew
    ys = sc.ys
    dys = sc.dys
    yq = sc.yq
    dyq = sc.dyq
    o_new = sc.o_new
    os = sc.os
    oq = sc.oq
    g_new = sc.g_new
    g_start = sc.g_start
    gs = sc.gs
    gd_cur = sc.gd_cur
    gd_new = sc.gd_new
    scale = sc.scale
    v_start = sc.v_start
    v_end = sc.v_end
    v_loc = sc.v_loc
    tq = sc.tq
    vq = sc.vq
    yf = sc.yf
    frame = w.frame
    frame_factor = sv[SV_FRAME]
    event_scales(model, p, scale)
    rtol = sv[SV_RTOL]
    h_min = sv[SV_HMIN]
    dt_out = sv[SV_OUT_DT]
    max_steps = sv[SV_MAX_STEPS]
    f_stop = sv[SV_F_STOP]
    i_floor = int(sv[SV_FLOOR_STATE])
    floor = sv[SV_FLOOR]
    h = h_state[0]
    err_old = h_state[1]
    rejected_last = h_state[2] != 0.0
    event_rates(model, y, mode, p, gd_cur)
    swapped = False

    while t < t_return and t < t_final:
        # Back to the driver, to empty the buffers, before one more step could overfill them.
        free = out_y.shape[0] - (ptr[PTR_NEXT] - ptr[PTR_BASE])
        if (free < ptr[PTR_RESERVE] and free <= ptr[PTR_TOTAL] - ptr[PTR_NEXT]) or clog.shape[0] - (
            ptr[PTR_LOG_NEXT] - ptr[PTR_LOG_BASE]
        ) < room:
            break
        if stats[ST_ACC] + stats[ST_REJ] >= max_steps:
            stats[ST_STATUS] = STATUS_MAX_STEPS
            break
        # Step cap: a fraction of the local contact period while in contact.
        h_max = sv[SV_HMAX_FREE]
        if o_cur[i_in_contact] > 0.0:
            h_max = sv[SV_HMAX_CONTACT]
            if o_cur[i_period] > 0.0:
                h_max = min(h_max, sv[SV_FRAC] * 2.0 * np.pi * np.sqrt(o_cur[i_period]))
        h = min(h, h_max)
        last = False
        if t + h >= t_final:
            h = t_final - t
            last = True
        if h < h_min:
            stats[ST_STATUS] = STATUS_UNDERFLOW
            break

        # The rate of this step's coordinates (0: inertial; a non-finite spin rate is never one).
        omega = frame_factor * f[frame[0]] if frame_factor != 0.0 and frame.size > 0 else 0.0
        rk_step(model, t, y, f, h, mode, p, K, ytmp, ynew, o_new, work, omega, yf)
        stats[ST_RHS] += 6.0
        err = error_norm(K, h, y, ytmp, atol, rtol, n_err, tail0, tail1)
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

        # Accepted. Look for events between t and t + h: sign changes at the ends (a contact
        # function armed at exactly zero too), then grazing double crossings of the contacts.
        events(model, ynew, mode, p, o_new, g_new)
        event_rates(model, ynew, mode, p, gd_new)
        first = -1
        theta_first = 2.0
        have_end = False
        for k in range(g_cur.size):
            crossed = g_cur[k] > 0.0 and g_new[k] <= 0.0
            if not crossed and scale[k] > 0.0 and g_cur[k] == 0.0 and g_new[k] < 0.0:
                crossed = True
            if crossed:
                th, moved = locate_event(
                    model, peak_obs, k, t, h, y, K, mode, p, g_cur[k], g_new[k], 1.0, ys, dys, os,
                    gs, work, stats, v_loc,
                )
                if th < theta_first:
                    theta_first = th
                    first = k
                    # The peak channels at the event in the step's own mode: from the search,
                    # or the step end's if the search never left it.
                    if moved:
                        copy_into(v_end, v_loc)
                    else:
                        for j in range(n_peak):
                            v_end[j] = abs(o_new[peak_obs[j]])
                    have_end = True
            elif scale[k] > 0.0 and g_cur[k] > 0.0 and g_new[k] > 0.0 and gd_cur[k] < 0.0 and gd_new[k] > 0.0:
                th, moved = grazing_crossing(
                    model, peak_obs, k, t, h, y, K, mode, p, g_cur[k], g_new[k], gd_cur[k],
                    gd_new[k], GRAZING_MARGIN * scale[k], ys, dys, os, gs, work, stats, v_loc,
                )
                if th < theta_first:
                    theta_first = th
                    first = k
                    stats[ST_GRAZING] += 1.0
                    have_end = moved
                    if moved:
                        copy_into(v_end, v_loc)
        stats[ST_ACC] += 1.0
        for j in range(n_peak):
            v_start[j] = abs(o_cur[peak_obs[j]])
        drift = False
        if first >= 0:
            copy_into(g_start, g_cur)
            t_ev = t + theta_first * h
            _write_outputs(
                model, peak_obs, t, t_ev, h, y, K, mode, p, out_y, out_o, out_mode, out_peak, peak,
                ptr, dt_out, ys, dys, os, work, stats, False,
            )
            # The channels at the event in the step's own mode end this step's peak record.
            dense_state(model, y, K, h, theta_first, ys)
            if not have_end:
                rhs(model, t_ev, ys, mode, p, dys, os, work)
                stats[ST_RHS] += 1.0
                for j in range(n_peak):
                    v_end[j] = abs(os[peak_obs[j]])
            if peak_candidate(n_peak, v_start, v_end, pk_s):
                locate_peaks(
                    model, peak_obs, i_force, ch_force, ch_secondary, t, h, theta_first, y, K, mode,
                    p, v_start, v_end, pk_y, pk_K, pk_mode, pk_s, out_peak, peak, ptr, dt_out, yq,
                    dyq, oq, work, stats, tq, vq, clog, cstate,
                )
            remember_step(n_peak, t, h, theta_first, y, K, mode, v_start, v_end, pk_y, pk_K, pk_mode, pk_s)
            K, pk_K = pk_K, K
            swapped = not swapped
            dt = t_ev - t
            t = t_ev
            copy_into(y, ys)
            _switch(model, first, t, y, mode, p, f, o_cur, g_cur, work, sv, stats)
            # Events at the same instant (both ABs of a symmetric rotor, say): after the first
            # switch their functions are already past zero and would never be seen crossing,
            # so switch them here too. A coupled change the first switch caused is settled
            # inside apply_event; what is still past zero had crossed within this step.
            for k in range(g_cur.size):
                if k != first and g_start[k] > 0.0 and g_cur[k] <= 0.0:
                    _switch(model, k, t, y, mode, p, f, o_cur, g_cur, work, sv, stats)
            err_old = 1.0
        else:
            _write_outputs(
                model, peak_obs, t, t + h, h, y, K, mode, p, out_y, out_o, out_mode, out_peak, peak,
                ptr, dt_out, ys, dys, os, work, stats, True,
            )
            for j in range(n_peak):
                v_end[j] = abs(o_new[peak_obs[j]])
            if peak_candidate(n_peak, v_start, v_end, pk_s):
                locate_peaks(
                    model, peak_obs, i_force, ch_force, ch_secondary, t, h, 1.0, y, K, mode, p,
                    v_start, v_end, pk_y, pk_K, pk_mode, pk_s, out_peak, peak, ptr, dt_out, yq, dyq,
                    oq, work, stats, tq, vq, clog, cstate,
                )
            remember_step(n_peak, t, h, 1.0, y, K, mode, v_start, v_end, pk_y, pk_K, pk_mode, pk_s)
            copy_into(f, K[FSAL])
            K, pk_K = pk_K, K  # this step's stages are now the remembered ones
            swapped = not swapped
            dt = h
            t = t_final if last else t + h
            drift = False
            for k in range(g_cur.size):
                if scale[k] == 0.0 and g_cur[k] <= 0.0 and g_new[k] < g_cur[k]:
                    drift = True
            if drift:
                copy_into(g_start, g_cur)
            copy_into(y, ynew)
            copy_into(o_cur, o_new)
            copy_into(g_cur, g_new)
            if drift:
                _repair_slips(model, t, y, mode, p, f, o_cur, g_cur, g_start, scale, work, sv, stats)
            # PI step-size control.
            e = max(err, 1e-10)
            fac = SAFETY * e ** (-PI_ALPHA) * err_old**PI_BETA
            fac = min(FAC_MAX, max(FAC_MIN, fac))
            if rejected_last:
                fac = min(1.0, fac)
            if not last:
                h *= fac
            err_old = max(err, 1e-4)
        penetrating = False
        for k in contact_events:
            if g_cur[k] < 0.0:
                penetrating = True
        if first >= 0 or drift or penetrating:
            _repair_contacts(model, contact_events, t, y, mode, p, f, o_cur, g_cur, work, sv, stats)
            event_rates(model, y, mode, p, gd_cur)
        else:
            copy_into(gd_cur, gd_new)
        rejected_last = False

        log_contacts(
            ch_slot, ch_force, ch_secondary, ch_onset, peak_obs, t, mode, o_cur, v_end, ptr, clog,
            cstate, stats,
        )

        # Run-time bookkeeping and stop rules.
        for j in range(n_peak):
            v = max(abs(o_cur[peak_obs[j]]), v_end[j])
            if v > peak[j]:
                peak[j] = v
        if o_cur[i_force] > stats[ST_FN_MAX]:
            stats[ST_FN_MAX] = o_cur[i_force]
        invalid = False
        for i in range(valid_obs.size):
            if o_cur[valid_obs[i]] == 0.0:
                invalid = True
                if stats[valid_stat[i]] < 0.0:
                    stats[valid_stat[i]] = t
        if invalid:
            stats[ST_T_INVALID] += dt
            if sv[SV_STOP_INVALID] == 1.0:
                stats[ST_STATUS] = STATUS_INVALID
                break
        if o_cur[i_timed] > 0.0:
            stats[ST_T_CONTACT] += dt
        if o_cur[i_force] > f_stop:
            stats[ST_STATUS] = STATUS_FORCE
            break
        if i_floor >= 0 and y[i_floor] < floor:
            stats[ST_STATUS] = STATUS_FLOOR
            break

    if swapped:
        # The remembered stages sit in this call's own buffer: hand them back in the caller's.
        copy_rows_into(K, pk_K)
    if stats[ST_STATUS] == STATUS_RUNNING and t >= t_final:
        # Close the run with the sample at t_final, if it falls on the output grid.
        _write_outputs(
            model, peak_obs, t, t, 1.0, y, sc.K0, mode, p, out_y, out_o, out_mode,
            out_peak, peak, ptr, dt_out, ys, dys, os, work, stats, True,
        )
    h_state[0] = h
    h_state[1] = err_old
    h_state[2] = 1.0 if rejected_last else 0.0
    return t


@njit(cache=True, borrowed=True, error_model="numpy")
def start(model, t: float, st: State, p: np.ndarray) -> None:
    """Make the initial modes consistent and fill the derivative, observables and event values
    at (t, y): what ``integrate`` expects of its state on the first call."""
    rhs(model, t, st.y, st.mode, p, st.f, st.o, st.work)
    settle(model, t, st.y, st.mode, p, st.f, st.o, st.work)
    rhs(model, t, st.y, st.mode, p, st.f, st.o, st.work)
    events(model, st.y, st.mode, p, st.o, st.g)


def is_compiled(model) -> bool:
    """Whether ``integrate`` for ``model`` is compiled in this process or in Numba's on-disk
    cache (so that a first run can say why it waits); True when that cannot be told."""
    T = model.numba_type
    if any(sig[0] == T for sig in integrate.signatures):
        return True
    try:
        index = integrate._cache._cache_file._load_index()
    except Exception:  # numba's cache internals differ between versions: say nothing
        return True
    return any(key[0][0] == T for key in index)
