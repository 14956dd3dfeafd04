"""The binding of this model to the solver's contract, its wiring and its registry entry."""

from __future__ import annotations

from ...solver.contract import ModelTag, bind, wiring
from .. import ModelSpec
from ..common import hybrid
from ..common import layout as L
from .events import HOOKS, contact_event_rates, contact_event_scales, event_values
from .rhs import evaluate

WIRING = wiring(
    reads=(L.O_TCONTACT, L.O_IN_CONTACT, L.O_IN_RC, L.O_FN),
    peak_obs=L.PEAK_OBS,
    contact_events=L.CONTACT_EVENTS,
    channels=((L.MD_RC, L.O_FN, L.O_QMAX, L.ST_NRC),
              (L.MD_AC, L.O_FZ, L.O_QMAX, L.ST_NAC),
              (-1, L.O_FN_K[1], L.O_QMAX_K[1], L.ST_NRC_K[1])),
    validity=((L.O_VALID, L.ST_T_INV),),
    frame=(L.S_TH, ((L.S_X, L.S_Y), (L.S_VX, L.S_VY))),
)
TAG = ModelTag("rigid_3dof")
bind(TAG, WIRING, rhs=evaluate, events=event_values, event_rates=contact_event_rates,
     event_scales=contact_event_scales, apply_event=hybrid.apply_event,
     turn_slip=hybrid.turn_slip, settle=hybrid.settle_modes, hooks=HOOKS)

MODEL = ModelSpec(
    name="rigid_3dof",
    tag=TAG,
    wiring=WIRING,
    n_work=L.N_WORK,
    description="rigid rotor tilting about its centre of mass, one AB (Sun et al. 2021, model A)",
)
