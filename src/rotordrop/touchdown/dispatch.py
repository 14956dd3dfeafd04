"""The model-independent entry points the integrator calls, dispatching on ``p[P_MODEL]``.

One compiled integrator serves every model: each model provides the same five kernels
(right-hand side, event values, event action, mode settling, contact consistency) over its own
state table, and this branch picks them per call.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from . import events as ev_a
from . import events_b as ev_b
from .layout import MODEL_B, P_MODEL
from .rhs import evaluate as evaluate_a
from .rhs_b import evaluate_b


@njit(cache=True, error_model="numpy")
def evaluate(t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
             o: np.ndarray, work: np.ndarray) -> None:
    if p[P_MODEL] == MODEL_B:
        evaluate_b(t, y, mode, p, dy, o, work)
    else:
        evaluate_a(t, y, mode, p, dy, o, work)


@njit(cache=True, error_model="numpy")
def event_values(y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray,
                 g: np.ndarray) -> None:
    if p[P_MODEL] == MODEL_B:
        ev_b.event_values_b(y, mode, p, o, g)
    else:
        ev_a.event_values(y, mode, p, o, g)


@njit(cache=True, error_model="numpy")
def apply_event(ev: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray,
                dy: np.ndarray, o: np.ndarray, work: np.ndarray, stick_velocity: float,
                stats: np.ndarray, st_nrc: int, st_nac: int, st_t_rc: int, st_t_ac: int) -> None:
    if p[P_MODEL] == MODEL_B:
        ev_b.apply_event_b(ev, t, y, mode, p, dy, o, work, stick_velocity, stats, st_nrc, st_nac,
                           st_t_rc, st_t_ac)
    else:
        ev_a.apply_event(ev, t, y, mode, p, dy, o, work, stick_velocity, stats, st_nrc, st_nac,
                         st_t_rc, st_t_ac)


@njit(cache=True, error_model="numpy")
def settle_modes(t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
                 o: np.ndarray, work: np.ndarray) -> None:
    if p[P_MODEL] == MODEL_B:
        ev_b.settle_modes_b(t, y, mode, p, dy, o, work)
    else:
        ev_a.settle_modes(t, y, mode, p, dy, o, work)


@njit(cache=True, error_model="numpy")
def contact_consistency(y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray) -> bool:
    if p[P_MODEL] == MODEL_B:
        return ev_b.contact_consistency_b(y, mode, p, o)
    return ev_a.contact_consistency(y, mode, p, o)
