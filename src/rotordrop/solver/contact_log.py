"""The contact log: one row per contact of each channel (onset, end, peak force and its time,
peak of the channel's secondary observable), kept while the run goes."""

from __future__ import annotations

import numpy as np

from .._jit import njit
from .layout import (
    CS_COUNT,
    CS_LAST_ROW,
    CS_ON,
    CS_OPEN,
    CS_PEAK,
    CS_QMAX,
    CS_T_PEAK,
    LG_CH,
    LG_OFF,
    LG_ON,
    LG_PEAK,
    LG_QMAX,
    LG_T_PEAK,
    PTR_LOG_BASE,
    PTR_LOG_NEXT,
    ST_STATUS,
    STATUS_OUTPUT,
)


@njit(cache=True, borrowed=True, error_model="numpy")
def log_peak(
    ch: int, t_pk: float, v: float, ball: bool, ptr: np.ndarray, clog: np.ndarray, cstate: np.ndarray
) -> None:
    """A value of channel ``ch`` at t_pk into its open contact, or into its last closed one if
    it falls inside that contact (a peak found just behind the step that ended it)."""
    if cstate[ch, CS_OPEN] == 1.0 and t_pk >= cstate[ch, CS_ON]:
        if ball:
            cstate[ch, CS_QMAX] = max(cstate[ch, CS_QMAX], v)
        elif v > cstate[ch, CS_PEAK]:
            cstate[ch, CS_PEAK] = v
            cstate[ch, CS_T_PEAK] = t_pk
        return
    row = int(cstate[ch, CS_LAST_ROW]) - ptr[PTR_LOG_BASE]
    if cstate[ch, CS_LAST_ROW] < 0.0 or row < 0:
        return
    if clog[row, LG_ON] <= t_pk <= clog[row, LG_OFF]:
        if ball:
            clog[row, LG_QMAX] = max(clog[row, LG_QMAX], v)
        elif v > clog[row, LG_PEAK]:
            clog[row, LG_PEAK] = v
            clog[row, LG_T_PEAK] = t_pk


@njit(cache=True, borrowed=True, error_model="numpy")
def log_contacts(
    ch_slot: np.ndarray, ch_force: np.ndarray, ch_secondary: np.ndarray, ch_onset: np.ndarray,
    peak_obs: np.ndarray, t: float, mode: np.ndarray, o: np.ndarray, extra: np.ndarray,
    ptr: np.ndarray, clog: np.ndarray, cstate: np.ndarray, stats: np.ndarray,
) -> None:
    """After a step: fold the step-end values (and ``extra``, the peak channels at an event in
    the step's own mode) into the open contacts, then open and close contacts whose flags
    changed."""
    for ch in range(ch_slot.size):
        slot = ch_slot[ch]
        if slot < 0:
            continue
        f_now = abs(o[ch_force[ch]])
        q_now = abs(o[ch_secondary[ch]])
        if cstate[ch, CS_OPEN] == 1.0:
            for j in range(peak_obs.size):
                if peak_obs[j] == ch_force[ch] and extra[j] > cstate[ch, CS_PEAK]:
                    cstate[ch, CS_PEAK] = extra[j]
                    cstate[ch, CS_T_PEAK] = t
                elif peak_obs[j] == ch_secondary[ch]:
                    cstate[ch, CS_QMAX] = max(cstate[ch, CS_QMAX], extra[j])
            if f_now > cstate[ch, CS_PEAK]:
                cstate[ch, CS_PEAK] = f_now
                cstate[ch, CS_T_PEAK] = t
            cstate[ch, CS_QMAX] = max(cstate[ch, CS_QMAX], q_now)
        on = mode[slot] == 1
        was_open = cstate[ch, CS_OPEN] == 1.0
        onsets = int(stats[ch_onset[ch]] - cstate[ch, CS_COUNT])
        cstate[ch, CS_COUNT] = stats[ch_onset[ch]]
        if was_open and (not on or onsets > 0):
            # Ended here (or ended and began again within the step).
            if not log_row(
                ch, cstate[ch, CS_ON], t, cstate[ch, CS_PEAK], cstate[ch, CS_T_PEAK],
                cstate[ch, CS_QMAX], ptr, clog, cstate, stats,
            ):
                return
            cstate[ch, CS_OPEN] = 0.0
        opened = 1 if on and cstate[ch, CS_OPEN] == 0.0 else 0
        # Contacts that began and ended inside this step: zero length at its end.
        for _ in range(onsets - opened):
            if not log_row(ch, t, t, f_now, t, q_now, ptr, clog, cstate, stats):
                return
        if opened:
            cstate[ch, CS_OPEN] = 1.0
            cstate[ch, CS_ON] = t
            cstate[ch, CS_PEAK] = f_now
            cstate[ch, CS_T_PEAK] = t
            cstate[ch, CS_QMAX] = q_now


@njit(cache=True, borrowed=True, error_model="numpy")
def log_row(
    ch: int, t_on: float, t_off: float, peak: float, t_peak: float, qmax: float, ptr: np.ndarray,
    clog: np.ndarray, cstate: np.ndarray, stats: np.ndarray,
) -> bool:
    """Append one contact to the log (False, and the run's status set, if it has no room)."""
    row = ptr[PTR_LOG_NEXT] - ptr[PTR_LOG_BASE]
    if row >= clog.shape[0]:
        stats[ST_STATUS] = STATUS_OUTPUT
        return False
    clog[row, LG_CH] = ch
    clog[row, LG_ON] = t_on
    clog[row, LG_OFF] = t_off
    clog[row, LG_PEAK] = peak
    clog[row, LG_T_PEAK] = t_peak
    clog[row, LG_QMAX] = qmax
    cstate[ch, CS_LAST_ROW] = ptr[PTR_LOG_NEXT]
    ptr[PTR_LOG_NEXT] += 1
    return True
