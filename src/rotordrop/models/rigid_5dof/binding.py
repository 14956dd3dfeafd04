"""The binding of this model to the solver's contract, its wiring and its registry entry."""

from __future__ import annotations

from ...solver.contract import ModelTag, bind, wiring
from .. import ModelSpec
from ..common import hybrid
from ..common import layout as L
from . import layout as LB
from .events import HOOKS, contact_event_rates_b, contact_event_scales_b, event_values_b
from .rhs import evaluate_b

WIRING = wiring(
    reads=(L.O_TCONTACT, L.O_IN_CONTACT, L.O_IN_RC, L.O_FN),
    peak_obs=L.PEAK_OBS,
    contact_events=L.CONTACT_EVENTS,
    channels=((LB.MB_RC, L.O_FN, L.O_QMAX, L.ST_NRC),
              (LB.MB_AC, L.O_FZ, L.O_QMAX, L.ST_NAC),
              *((LB.MB_RC_K[k], L.O_FN_K[k], L.O_QMAX_K[k], L.ST_NRC_K[k])
                for k in range(1, LB.N_ST))),
    validity=tuple((L.O_VALID_K[k], L.ST_T_INV_K[k]) for k in range(LB.N_ST)),
    frame=(LB.B_TH, ((LB.B_X0, LB.B_Y0), (LB.B_PX, LB.B_PY), (LB.B_VX0, LB.B_VY0),
                     (LB.B_WX, LB.B_WY),
                     *((LB.B_SX_K[k], LB.B_SY_K[k]) for k in range(LB.N_ST)),
                     *((LB.B_SVX_K[k], LB.B_SVY_K[k]) for k in range(LB.N_ST)),
                     *zip(LB.B_QX_J, LB.B_QY_J, strict=True))),
)
TAG = ModelTag("rigid_5dof")
bind(TAG, WIRING, rhs=evaluate_b, events=event_values_b, event_rates=contact_event_rates_b,
     event_scales=contact_event_scales_b, apply_event=hybrid.apply_event,
     turn_slip=hybrid.turn_slip, settle=hybrid.settle_modes, hooks=HOOKS)

MODEL = ModelSpec(
    name="rigid_5dof",
    tag=TAG,
    wiring=WIRING,
    n_work=L.N_WORK,
    description="free 5-DOF rigid rotor on an upper and a lower AB (Sun et al. 2021, model B)",
)
