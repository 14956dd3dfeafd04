"""Model B: event functions, and its friction interfaces and contacts for the shared mode
logic (:mod:`..common.hybrid`), per AB.

Events go from > 0 to ≤ 0: contact on/off by ±(r_k − c_k) and ±δ_a; a slipping interface by
its direction times its slip velocity; a stuck one by its stick margin. Each interface is
described once in ``interface`` (mode slot, margin, stick force, slip velocity, whether it is
active), so the two ABs share every rule, with model A's.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ..common.hybrid import contact_table
from ..common.layout import (
    EV_AX,
    EV_AXIAL,
    EV_CYL,
    EV_CYL_L,
    EV_FACE,
    EV_RADIAL,
    EV_RADIAL_L,
    EV_RING,
    EV_RING_L,
    N_EVENT,
    O_DV,
    O_DV_L,
    O_FF,
    O_FF_L,
    O_FN,
    O_FN_L,
    O_FZ,
    O_FZR,
    O_G_AX,
    O_G_CYL,
    O_G_CYL_L,
    O_G_FACE,
    O_G_RING,
    O_G_RING_L,
    O_R,
    O_R_L,
    O_TE,
    O_TR,
    O_TR_L,
    O_VE,
    ST_NAC,
    ST_NRC,
    ST_NRC_L,
    ST_T_AC,
    ST_T_RC,
    ST_T_RC_L,
)
from ..common.physics import polar_kinematics
from .layout import (
    B_BD,
    B_BD_L,
    B_VZ,
    B_Z,
    MB_AC,
    MB_AX,
    MB_CYL,
    MB_CYL_L,
    MB_FACE,
    MB_RC,
    MB_RC_L,
    MB_RING,
    MB_RING_L,
    PB_AXIAL_LITERAL,
    PB_CLEAR,
    PB_CLEAR_L,
    PB_GAP_A,
    PB_H_L,
    PB_H_U,
    PB_LOWER_ON,
)
from .rhs import ab_point

N_IFACE = 6
IF_CYL, IF_CYL_L, IF_FACE, IF_RING, IF_RING_L, IF_AX = range(N_IFACE)


@njit(cache=True, error_model="numpy")
def interface(i: int, y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray):
    """(mode slot, stick margin, stick force, slip velocity, active) of interface ``i``
    (common.hybrid's hook)."""
    lower_on = p[PB_LOWER_ON] == 1.0
    if i == IF_CYL:
        return MB_CYL, o[O_G_CYL], o[O_FF], o[O_DV], mode[MB_RC] == 1 and o[O_FN] > 0.0
    if i == IF_CYL_L:
        return (MB_CYL_L, o[O_G_CYL_L], o[O_FF_L], o[O_DV_L],
                lower_on and mode[MB_RC_L] == 1 and o[O_FN_L] > 0.0)
    if i == IF_FACE:
        return MB_FACE, o[O_G_FACE], o[O_TE], o[O_VE], mode[MB_AC] == 1 and o[O_FZ] > 0.0
    if i == IF_RING:
        return MB_RING, o[O_G_RING], o[O_TR], y[B_BD], True
    if i == IF_RING_L:
        return MB_RING_L, o[O_G_RING_L], o[O_TR_L], y[B_BD_L], lower_on
    any_rc = mode[MB_RC] == 1 or (lower_on and mode[MB_RC_L] == 1)
    return (MB_AX, o[O_G_AX], o[O_FZR], y[B_VZ],
            any_rc and (p[PB_AXIAL_LITERAL] == 1.0 or mode[MB_AC] == 0))


# Per event: the interface of a stick/slip event; what a contact event switches.
_EVENT_INTERFACE = np.full(N_EVENT, IF_AX, dtype=np.int64)
_EVENT_INTERFACE[[EV_CYL, EV_CYL_L, EV_FACE, EV_RING, EV_RING_L]] = (
    IF_CYL, IF_CYL_L, IF_FACE, IF_RING, IF_RING_L)
_CONTACTS = contact_table(N_EVENT, {EV_RADIAL: (MB_RC, IF_CYL, ST_NRC, ST_T_RC, False),
                                    EV_RADIAL_L: (MB_RC_L, IF_CYL_L, ST_NRC_L, ST_T_RC_L, False),
                                    EV_AXIAL: (MB_AC, IF_FACE, ST_NAC, ST_T_AC, True)})


@njit(cache=True, error_model="numpy")
def tables():
    """(interfaces, the axial one, event → interface, event → contact): common.hybrid's."""
    return N_IFACE, IF_AX, _EVENT_INTERFACE, _CONTACTS


HOOKS = {"interface": interface, "tables": tables}


@njit(cache=True, error_model="numpy")
def event_values_b(y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray, g: np.ndarray) -> None:
    """The event functions, written out (this runs twice per step; ``_iface`` serves the rarer
    event handling)."""
    lower_on = p[PB_LOWER_ON] == 1.0
    rc = mode[MB_RC] == 1
    rc_l = lower_on and mode[MB_RC_L] == 1
    ac = mode[MB_AC] == 1
    dr = o[O_R] - p[PB_CLEAR]
    g[EV_RADIAL] = dr if rc else -dr
    if lower_on:
        dr_l = o[O_R_L] - p[PB_CLEAR_L]
        g[EV_RADIAL_L] = dr_l if rc_l else -dr_l
    else:
        g[EV_RADIAL_L] = 1.0
    da = -(y[B_Z] + p[PB_GAP_A])
    g[EV_AXIAL] = da if ac else -da
    m = mode[MB_CYL]
    g[EV_CYL] = (m * o[O_DV] if m != 0 else o[O_G_CYL]) if rc else 1.0
    m = mode[MB_CYL_L]
    g[EV_CYL_L] = (m * o[O_DV_L] if m != 0 else o[O_G_CYL_L]) if rc_l else 1.0
    m = mode[MB_FACE]
    g[EV_FACE] = (m * o[O_VE] if m != 0 else o[O_G_FACE]) if ac else 1.0
    m = mode[MB_RING]
    g[EV_RING] = m * y[B_BD] if m != 0 else o[O_G_RING]
    m = mode[MB_RING_L]
    g[EV_RING_L] = (m * y[B_BD_L] if m != 0 else o[O_G_RING_L]) if lower_on else 1.0
    m = mode[MB_AX]
    ax_on = (rc or rc_l) and (p[PB_AXIAL_LITERAL] == 1.0 or not ac)
    g[EV_AX] = (m * y[B_VZ] if m != 0 else o[O_G_AX]) if ax_on else 1.0


@njit(cache=True, error_model="numpy")
def contact_event_rates_b(y: np.ndarray, mode: np.ndarray, p: np.ndarray, gd: np.ndarray) -> None:
    """Model B's contact event rates: ṙ at each AB point, −ż at the end face, signed as g (0 for
    the other events)."""
    gd[:] = 0.0
    for ev, slot, h, on in ((EV_RADIAL, MB_RC, p[PB_H_U], True),
                            (EV_RADIAL_L, MB_RC_L, p[PB_H_L], p[PB_LOWER_ON] == 1.0)):
        if not on:
            continue
        x, yy, vx, vy = ab_point(y, h)
        rdot = polar_kinematics(x, yy, vx, vy)[3]
        gd[ev] = rdot if mode[slot] == 1 else -rdot
    gd[EV_AXIAL] = -y[B_VZ] if mode[MB_AC] == 1 else y[B_VZ]


@njit(cache=True, error_model="numpy")
def contact_event_scales_b(p: np.ndarray, scale: np.ndarray) -> None:
    """Clearances and the axial gap of model B's contact events; 0 for the others."""
    scale[:] = 0.0
    scale[EV_RADIAL] = p[PB_CLEAR]
    scale[EV_AXIAL] = p[PB_GAP_A]
    if p[PB_LOWER_ON] == 1.0:
        scale[EV_RADIAL_L] = p[PB_CLEAR_L]
