"""Python driver: validate, pack, integrate (returning for progress and the whirl check), classify,
package a Result."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from ..config import Config
from . import layout as L
from .events import event_values, settle_modes
from .integrator import integrate
from .pack import (
    absolute_tolerances,
    initial_contact_problems,
    initial_mode,
    initial_state,
    mode_fields,
    n_error_states,
    n_output_samples,
    output_plan_problems,
    pack_parameters,
    solver_vector,
    state_index,
)
from .result import Result, build_dataset
from .rhs import evaluate
from .stopping import TERMINATION_BY_STATUS
from .whirl import classify_whirl, filter_length_s, stops_run

ProgressCallback = Callable[[float, float], Any]


def simulate(cfg: Config, *, progress: ProgressCallback | bool | None = None) -> Result:
    """Simulate one touchdown. Termination is a value (``Result.termination``), not an exception.

    ``progress`` is a callable ``(t_now, t_end)`` called ``solver.segments`` times over the run,
    or ``True`` for a tqdm bar over simulated time. The kernel returns to Python at those points
    (and at the whirl check) without ending a step there, so neither changes a number.
    """
    if not isinstance(cfg, Config):
        raise TypeError("cfg must be a rotordrop Config (see rotordrop.load_preset)")
    cfg = Config.model_validate(cfg.model_dump())  # re-validate: never run an invalid case
    if problems := initial_contact_problems(cfg) + output_plan_problems(cfg):
        from ..casefile import ConfigError

        raise ConfigError(problems)
    wall0 = time.perf_counter()
    p = pack_parameters(cfg)
    y = initial_state(cfg)
    mode = initial_mode(y, p, cfg.initial_state.inner_ring_speed_rad_s)
    atol = absolute_tolerances(cfg)
    sv = solver_vector(cfg)
    t_end = cfg.stop.t_end_s
    dt_out = sv[L.SV_OUT_DT]
    n_out = n_output_samples(cfg)
    n_state = y.size
    n_err = n_error_states(cfg)
    out_y = np.zeros((n_out, n_state))
    out_o = np.zeros((n_out, L.N_OBS))
    out_mode = np.zeros((n_out, len(mode_fields(cfg))))
    out_peak = np.zeros((n_out, L.N_PEAK))
    ptr = np.zeros(1, dtype=np.int64)
    peak = np.zeros(L.N_PEAK)
    stats = np.zeros(L.N_STAT)
    stats[L.ST_T_RC] = -1.0
    stats[L.ST_T_AC] = -1.0
    stats[L.ST_T_RC_L] = -1.0
    stats[L.ST_T_INV] = -1.0
    stats[L.ST_T_INV_L] = -1.0
    f = np.zeros(n_state)
    o_cur = np.zeros(L.N_OBS)
    g_cur = np.zeros(L.N_EVENT)
    work = np.zeros(L.N_WORK)
    # A start in contact (only with initial_state.allow_initial_contact) is a contact at t = 0.
    fields = [name for name, _, _ in mode_fields(cfg)]
    for flag, st_n, st_t in (("radial_contact", L.ST_NRC, L.ST_T_RC),
                             ("axial_contact", L.ST_NAC, L.ST_T_AC),
                             ("radial_contact_lower", L.ST_NRC_L, L.ST_T_RC_L)):
        if flag in fields and mode[fields.index(flag)] == 1:
            stats[st_n] += 1.0
            stats[st_t] = 0.0
    evaluate(0.0, y, mode, p, f, o_cur, work)
    settle_modes(0.0, y, mode, p, f, o_cur, work)
    evaluate(0.0, y, mode, p, f, o_cur, work)
    event_values(y, mode, p, o_cur, g_cur)
    h_state = np.array([cfg.solver.first_step_s, 1.0, 0.0])
    # The last accepted step (dense output and peak channels) for the peak search.
    pk_y = np.zeros(n_state)
    pk_K = np.zeros((7, n_state))
    pk_mode = np.zeros_like(mode)
    pk_s = np.zeros(4 + 2 * L.N_PEAK)

    returns = np.linspace(0.0, t_end, cfg.solver.segments + 1)[1:]
    check_t = cfg.stop.whirl_check_time_s
    check = cfg.stop.stop_on_backward_whirl and check_t < t_end
    # The whirl check is a step end (the paper stops *at* 0.5 s); the progress points are not.
    stops = [check_t, t_end] if check else [t_end]
    bar = None
    if progress is True:
        from tqdm.auto import tqdm

        bar = tqdm(total=t_end, unit="s", desc="touchdown", leave=False)
    t = 0.0
    termination = "completed"
    t_kernel = 0.0
    for t_stop in stops:
        while t < t_stop and termination == "completed":
            i_ret = int(np.searchsorted(returns, t, side="right"))
            t_ret = min(float(returns[i_ret]) if i_ret < returns.size else t_stop, t_stop)
            tk = time.perf_counter()
            t = integrate(t, t_ret, t_stop, y, f, mode, p, atol, sv, n_err, h_state, stats, out_y,
                          out_o, out_mode, out_peak, ptr, peak, o_cur, g_cur, pk_y, pk_K, pk_mode,
                          pk_s)
            t_kernel += time.perf_counter() - tk
            if bar is not None:
                bar.update(t - bar.n)
            elif callable(progress):
                progress(t, t_end)
            status = int(stats[L.ST_STATUS])
            if status != L.STATUS_RUNNING:
                termination = TERMINATION_BY_STATUS[status]
            elif not np.all(np.isfinite(y[:n_err])):
                termination = "numerical_failure"
        if termination != "completed":
            break
        if check and t_stop == check_t and _backward_at_check(cfg, out_y[: int(ptr[0])], stats,
                                                              dt_out):
            termination = "backward_whirl"
            break
    if bar is not None:
        bar.close()
    k = int(ptr[0])
    wall = time.perf_counter() - wall0
    ds = build_dataset(
        cfg, np.arange(k) * dt_out, out_y[:k], out_o[:k], out_mode[:k], out_peak[:k]
    )
    res = Result.from_run(cfg, ds, termination, stats, t, y, wall)
    res.stats["integration_wall_time_s"] = t_kernel
    if k > 1:
        from ..analysis.metrics import touchdown_metrics

        res.summary.update(touchdown_metrics(ds, cfg, res.stats))
    from ..analysis.invariants import check_invariants

    reasons = [f"numerical failure: {termination}"] if res.is_numerical_failure else []
    reasons += check_invariants(ds, cfg, res.summary, res.stats)
    res.summary["valid_result"] = not reasons
    res.summary["invalid_reasons"] = reasons
    return res


def _backward_at_check(cfg: Config, out_y: np.ndarray, stats: np.ndarray, dt_out: float) -> bool:
    """The paper's stop rule at the check time: the whirl verdict over the check window, at
    every AB that has touched, against ``stop.backward_whirl_rule``."""
    t_s = np.arange(out_y.shape[0]) * dt_out
    t1 = cfg.stop.whirl_check_time_s
    t0 = t1 - cfg.stop.whirl_check_window_s
    bearings = [("", L.ST_T_RC)]
    if cfg.model == "B" and cfg.lower_bearing.enabled:
        bearings.append(("_lower", L.ST_T_RC_L))
    spin = out_y[:, state_index(cfg, "spin_speed")]
    for suffix, st_first in bearings:
        verdict = classify_whirl(
            t_s, out_y[:, state_index(cfg, "whirl_angle" + suffix)],
            out_y[:, state_index(cfg, "inner_ring_speed" + suffix)], spin, t0, t1,
            filter_s=filter_length_s(cfg),
            ring_stopped_speed_rad_s=cfg.stop.ring_stopped_fraction * cfg.initial_state.spin_speed_rad_s,
            had_contact=stats[st_first] >= 0.0)
        if stops_run(verdict, cfg.stop.backward_whirl_rule):
            return True
    return False
