"""A plain driver of the generic integrator: a model, its initial state and parameters in, the
sampled solution and the statistics out, all in memory. The touchdown driver
(:mod:`rotordrop.touchdown.driver`) is the production one (bounded buffers, files, stop
rules); this one serves new models, the analytic tests and the examples."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .contract import ModelTag
from .integrator import Output, State, integrate, peak_memory, start
from .layout import (
    CS_COUNT,
    CS_LAST_ROW,
    CS_ON,
    CS_OPEN,
    CS_PEAK,
    CS_QMAX,
    CS_T_PEAK,
    N_CSTATE,
    N_LOG,
    N_PTR,
    N_SOLVER_STAT,
    PTR_LOG_BASE,
    PTR_LOG_NEXT,
    PTR_NEXT,
    PTR_RESERVE,
    PTR_TOTAL,
    ST_STATUS,
    STATUS_RUNNING,
    solver_vector,
)


@dataclass
class Solution:
    """Samples at t = k·dt_out (state, observables, mode, peak-hold channels), the contact log,
    the statistics (solver's first, the model's after ``N_SOLVER_STAT``) and the end point."""

    t: np.ndarray
    y: np.ndarray
    o: np.ndarray
    mode: np.ndarray
    peak: np.ndarray
    log: np.ndarray
    stats: np.ndarray
    t_end: float
    y_end: np.ndarray
    status: int


def solve(
    model: ModelTag, y0: np.ndarray, mode0: np.ndarray, p: np.ndarray, t_end: float, *, n_obs: int,
    n_event: int, n_work: int = 0, model_stats: np.ndarray | None = None, rtol: float = 1e-8,
    atol: float | np.ndarray = 1e-10, n_error_states: int | None = None,
    dt_out: float | None = None, h_max: float = np.inf, h_max_contact: float | None = None,
    contact_fraction: float = 0.1, first_step: float = 1e-4, h_min: float = 1e-16,
    max_steps: int = 10_000_000, stick_velocity: float = 0.0, force_stop: float = np.inf,
    stop_out_of_validity: bool = False, log_rows: int = 4096,
) -> Solution:
    """Integrate ``model`` (a bound :class:`~.contract.ModelTag`) from (0, y0) in mode ``mode0``
    to ``t_end``.

    ``model_stats``: the initial values of the model's own statistics, which follow the solver's
    (a first-time statistic starts at −1); it must be as long as the model writes (the kernel
    does not check its indices). Those the wiring names as first-invalid times start at −1.
    A contact flag already set in ``mode0`` is a contact at t = 0: counted and logged.
    ``dt_out`` defaults to t_end / 1000.
    """
    wiring = model.wiring
    if wiring is None:
        raise TypeError(f"model {model.name!r} is not bound (rotordrop.solver.contract.bind)")
    y = np.array(y0, dtype=np.float64)
    mode = np.array(mode0, dtype=np.int64)
    n = y.size
    dt_out = t_end / 1000 if dt_out is None else dt_out
    n_out = int(np.floor(t_end / dt_out + 1e-9)) + 2
    sv = solver_vector(
        rtol=rtol, h_max_free=h_max, h_max_contact=h_max if h_max_contact is None else h_max_contact,
        contact_fraction=contact_fraction, h_min=h_min, max_steps=max_steps, output_dt=dt_out,
        stick_velocity=stick_velocity, n_error_states=n if n_error_states is None else n_error_states,
        force_stop=force_stop, stop_out_of_validity=stop_out_of_validity)
    atol_v = np.broadcast_to(np.asarray(atol, dtype=np.float64), (n,)).copy()
    own = np.zeros(0) if model_stats is None else np.asarray(model_stats, dtype=np.float64)
    stats = np.concatenate([np.zeros(N_SOLVER_STAT), own])
    used = np.concatenate([wiring.valid_stat, wiring.channel_onset_stat])
    if used.size and used.max() >= stats.size:
        raise ValueError(f"model_stats has {own.size} entries; the wiring names statistic "
                         f"{used.max() - N_SOLVER_STAT} of the model's")
    stats[wiring.valid_stat] = -1.0
    n_peak = wiring.peak_obs.size
    n_ch = wiring.channel_slot.size
    st = State(
        y, np.zeros(n), mode, np.zeros(n_obs), np.zeros(n_event), np.zeros(max(n_work, 1)),
        np.array([first_step, 1.0, 0.0]),
    )
    ptr = np.zeros(N_PTR, dtype=np.int64)
    ptr[PTR_TOTAL] = n_out
    ptr[PTR_RESERVE] = 0  # one buffer holds the whole run: never return to empty it
    cstate = np.zeros((n_ch, N_CSTATE))
    cstate[:, CS_LAST_ROW] = -1.0
    out = Output(
        np.zeros((n_out, n)), np.zeros((n_out, n_obs)), np.zeros((n_out, mode.size)),
        np.zeros((n_out, n_peak)), np.zeros(n_peak), ptr, np.full((log_rows, N_LOG), np.nan),
        cstate,
    )
    mem = peak_memory(n, mode, n_peak)
    start(model, 0.0, st, p)
    for ch, slot in enumerate(wiring.channel_slot):
        if slot >= 0 and mode[slot] == 1:
            stats[wiring.channel_onset_stat[ch]] += 1.0
            cstate[ch, CS_OPEN] = 1.0
            cstate[ch, CS_ON] = 0.0
            cstate[ch, CS_PEAK] = abs(st.o[wiring.channel_force[ch]])
            cstate[ch, CS_QMAX] = abs(st.o[wiring.channel_secondary[ch]])
        cstate[ch, CS_COUNT] = stats[wiring.channel_onset_stat[ch]]
    t = 0.0
    while t < t_end and stats[ST_STATUS] == STATUS_RUNNING:
        t_before = t
        t = integrate(model, t, t_end, t_end, st, p, atol_v, sv, stats, out, mem)
        if t == t_before and stats[ST_STATUS] == STATUS_RUNNING:
            raise RuntimeError("the contact log is full: raise log_rows")
    k = int(ptr[PTR_NEXT])
    n_log = int(ptr[PTR_LOG_NEXT] - ptr[PTR_LOG_BASE])
    log = out.log[:n_log]
    # Contacts still open at the end are logged with no end time.
    still = [
        (ch, cstate[ch, CS_ON], np.nan, cstate[ch, CS_PEAK], cstate[ch, CS_T_PEAK], cstate[ch, CS_QMAX])
        for ch in range(n_ch)
        if cstate[ch, CS_OPEN] == 1.0
    ]
    if still:
        log = np.vstack([log, np.array(still)])
    return Solution(
        np.arange(k) * dt_out, out.y[:k].copy(), out.o[:k].copy(), out.mode[:k].copy(),
        out.peak[:k].copy(), log.copy(), stats, t, y.copy(), int(stats[ST_STATUS]),
    )
