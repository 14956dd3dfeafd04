"""A Jeffcott rotor on one station (a rigid stator ring): the smallest model the generic
integrator runs, and the worked example of ``docs/architecture.md``."""

from __future__ import annotations

import numpy as np

from ..._jit import njit
from ...solver.contract import ModelTag, bind, wiring
from ...solver.layout import N_SOLVER_STAT
from .. import ModelSpec
from . import kernel as K

# The model's own statistics, after the solver's, and their initial values (a first time
# starts at −1: not yet).
ST_ONSETS, ST_FIRST_CONTACT, ST_FIRST_INVALID = range(N_SOLVER_STAT, N_SOLVER_STAT + 3)
MODEL_STATS0 = (0.0, -1.0, -1.0)


@njit(cache=True, borrowed=True, error_model="numpy")
def _apply_event(ev, t, y, mode, p, dy, o, work, stick_velocity, stats) -> None:
    K.apply_event(ev, t, y, mode, p, dy, o, work, stick_velocity, stats, ST_ONSETS,
                  ST_FIRST_CONTACT)


WIRING = wiring(
    reads=(K.O_PERIOD, K.O_IN_CONTACT, K.O_IN_CONTACT, K.O_FN),
    peak_obs=(K.O_FN,),
    contact_events=(K.EV_CONTACT,),
    channels=((K.MD_CONTACT, K.O_FN, K.O_FN, ST_ONSETS),),
    validity=((K.O_VALID, ST_FIRST_INVALID),),
)

TAG = ModelTag("jeffcott")
bind(TAG, WIRING, rhs=K.rhs, events=K.events, event_rates=K.event_rates, event_scales=K.event_scales,
     apply_event=_apply_event, turn_slip=K.turn_slip, settle=K.settle)

MODEL = ModelSpec(
    name="jeffcott",
    tag=TAG,
    wiring=WIRING,
    n_work=1,
    description="Jeffcott rotor rubbing on one rigid stator ring (worked example)",
)


def parameters(*, mass_kg: float, stiffness_N_m: float, damping_N_s_m: float,
               unbalance_kg_m: float, spin_speed_rad_s: float, clearance_m: float,
               contact_stiffness_N_m: float, contact_damping_s: float = 0.0,
               friction_coefficient: float = 0.0, journal_radius_m: float = 0.0,
               gravity_m_s2: float = 0.0) -> np.ndarray:
    """The parameter vector (SI; gravity along −y)."""
    p = np.zeros(K.N_PARAM)
    p[K.P_M] = mass_kg
    p[K.P_K] = stiffness_N_m
    p[K.P_C] = damping_N_s_m
    p[K.P_U] = unbalance_kg_m
    p[K.P_OMEGA] = spin_speed_rad_s
    p[K.P_GRAV] = gravity_m_s2
    p[K.P_CLEAR] = clearance_m
    p[K.P_KC] = contact_stiffness_N_m
    p[K.P_CD] = contact_damping_s
    p[K.P_MU] = friction_coefficient
    p[K.P_R] = journal_radius_m
    return p


def simulate(p: np.ndarray, t_end_s: float, *, x0_m: float = 0.0, y0_m: float = 0.0,
             rtol: float = 1e-8, dt_out_s: float | None = None, max_step_s: float = 1e-3):
    """Run the model from rest at (x0, y0) out of contact; a :class:`rotordrop.solver.run.Solution`."""
    from ...solver.run import solve

    return solve(TAG, [x0_m, y0_m, 0.0, 0.0, 0.0], [0, 1], p, t_end_s,
                 n_obs=K.N_OBS, n_event=K.N_EVENT, n_work=MODEL.n_work,
                 model_stats=MODEL_STATS0, rtol=rtol, atol=1e-12, n_error_states=4,
                 dt_out=dt_out_s, h_max=max_step_s)
