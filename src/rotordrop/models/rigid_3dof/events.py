"""Event functions and mode transitions of the hybrid touchdown model (model.md §8.2-8.3).

These are model A's (model B's are in ``rigid_5dof``); the generic integrator reaches them
through the model's binding. What happens at an event (which mode changes how) is the shared
mode logic of :mod:`..common.hybrid`, which reads this model's interfaces from ``interface``.

Every event function is written so that the event happens when it goes from > 0 to ≤ 0:

* contact on/off: ±(r − c) and ±δ_a, the sign chosen by the current contact flag;
* an interface in slip with direction s: g = s·(slip velocity), so the event is the slip
  velocity reaching zero (then: stick if the stick force is within the bound, else reverse);
* an interface in stick: g = the stick margin μ_s N (1 + hysteresis) − |stick force|.

A slip event is armed only once its function has been positive, which keeps a freshly
released interface (slip velocity still ≈ 0) from re-triggering at once.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit
from ..common.hybrid import contact_table
from ..common.layout import (
    EV_AX,
    EV_AXIAL,
    EV_CYL,
    EV_FACE,
    EV_RADIAL,
    EV_RING,
    MD_AC,
    MD_AX,
    MD_CYL,
    MD_FACE,
    MD_RC,
    MD_RING,
    N_EVENT,
    N_EVENT_A,
    O_CLEAR,
    O_DV,
    O_FF,
    O_FN,
    O_FZ,
    O_FZR,
    O_G_AX,
    O_G_CYL,
    O_G_FACE,
    O_G_RING,
    O_R,
    O_TE,
    O_TR,
    O_VE,
    P_AXIAL_LITERAL,
    P_CLEAR,
    P_FACE_LATERAL,
    P_GAP_A,
    P_ROW,
    S_BD,
    S_VX,
    S_VY,
    S_VZ,
    S_X,
    S_Y,
    S_Z,
    ST_NAC,
    ST_NRC,
    ST_T_AC,
    ST_T_RC,
)
from ..common.physics import polar_kinematics
from ..common.station import fixed_ring


@njit(cache=True, borrowed=True, error_model="numpy")
def event_values(y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray, g: np.ndarray) -> None:
    """Fill ``g`` (length N_EVENT) from the state, mode and observables at one point."""
    dr = o[O_R] - o[O_CLEAR]  # the clearance with its thermal growth
    da = -(y[S_Z] + p[P_GAP_A])  # signed: negative while the axial gap is open
    g[EV_RADIAL] = dr if mode[MD_RC] == 1 else -dr
    g[EV_AXIAL] = da if mode[MD_AC] == 1 else -da
    g[EV_CYL] = 1.0
    g[EV_FACE] = 1.0
    g[EV_AX] = 1.0
    if mode[MD_RC] == 1:
        g[EV_CYL] = mode[MD_CYL] * o[O_DV] if mode[MD_CYL] != 0 else o[O_G_CYL]
        if p[P_AXIAL_LITERAL] == 1.0 or mode[MD_AC] == 0:
            g[EV_AX] = mode[MD_AX] * y[S_VZ] if mode[MD_AX] != 0 else o[O_G_AX]
    if mode[MD_AC] == 1 and p[P_FACE_LATERAL] == 0.0:
        g[EV_FACE] = mode[MD_FACE] * o[O_VE] if mode[MD_FACE] != 0 else o[O_G_FACE]
    g[EV_RING] = ((mode[MD_RING] * y[S_BD] if mode[MD_RING] != 0 else o[O_G_RING])
                  if not fixed_ring(p, P_ROW) else 1.0)  # a bushing has no ring
    for k in range(N_EVENT_A, N_EVENT):
        g[k] = 1.0  # the lower-bearing events of model B never fire here


# ---- the friction interfaces and contacts, for the shared mode logic (common.hybrid) -----------
N_IFACE = 4
IF_CYL, IF_FACE, IF_RING, IF_AX = range(N_IFACE)


@njit(cache=True, borrowed=True, error_model="numpy")
def interface(
    i: int, y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray
) -> tuple[int, float, float, float, bool]:
    """(mode slot, stick margin, stick force, slip velocity, active) of interface ``i``."""
    if i == IF_CYL:
        return MD_CYL, o[O_G_CYL], o[O_FF], o[O_DV], mode[MD_RC] == 1 and o[O_FN] > 0.0
    if i == IF_FACE:
        return MD_FACE, o[O_G_FACE], o[O_TE], o[O_VE], mode[MD_AC] == 1 and o[O_FZ] > 0.0
    if i == IF_RING:
        return MD_RING, o[O_G_RING], o[O_TR], y[S_BD], not fixed_ring(p, P_ROW)
    # Settled whenever the AB touches; its margin is positive while it carries no friction.
    return MD_AX, o[O_G_AX], o[O_FZR], y[S_VZ], mode[MD_RC] == 1


# Per event: the interface of a stick/slip event; what a contact event switches.
_EVENT_INTERFACE = np.full(N_EVENT, IF_CYL, dtype=np.int64)
_EVENT_INTERFACE[[EV_FACE, EV_RING, EV_AX]] = IF_FACE, IF_RING, IF_AX
_CONTACTS = contact_table(N_EVENT, {EV_RADIAL: (MD_RC, IF_CYL, ST_NRC, ST_T_RC, False),
                                    EV_AXIAL: (MD_AC, IF_FACE, ST_NAC, ST_T_AC, True)})


@njit(cache=True, error_model="numpy")
def tables():
    """(interfaces, the axial one, event → interface, event → contact): common.hybrid's."""
    return N_IFACE, IF_AX, _EVENT_INTERFACE, _CONTACTS


HOOKS = {"interface": interface, "tables": tables}


@njit(cache=True, borrowed=True, error_model="numpy")
def contact_event_rates(y: np.ndarray, mode: np.ndarray, p: np.ndarray, gd: np.ndarray) -> None:
    """Time derivatives of the contact event functions at ``y`` (the others are left at 0).

    With the values at both ends of a step they give a cubic Hermite estimate of a contact
    function inside the step, which finds a grazing double crossing (model.md §8.2).
    """
    gd[:] = 0.0
    rdot = polar_kinematics(y[S_X], y[S_Y], y[S_VX], y[S_VY])[3]
    gd[EV_RADIAL] = rdot if mode[MD_RC] == 1 else -rdot
    gd[EV_AXIAL] = -y[S_VZ] if mode[MD_AC] == 1 else y[S_VZ]


@njit(cache=True, borrowed=True, error_model="numpy")
def contact_event_scales(p: np.ndarray, scale: np.ndarray) -> None:
    """The length each contact event function is measured against (clearance, axial gap); 0 for
    the events that are not contacts."""
    scale[:] = 0.0
    scale[EV_RADIAL] = p[P_CLEAR]
    scale[EV_AXIAL] = p[P_GAP_A]
