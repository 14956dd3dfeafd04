"""Model B: event functions, and its friction interfaces and contacts for the shared mode
logic (:mod:`..common.hybrid`), per AB.

Events go from > 0 to ≤ 0: contact on/off by ±(r_k − c_k) and ±δ_a; a slipping interface by
its direction times its slip velocity; a stuck one by its stick margin. Each interface is
described once in ``interface`` (mode slot, margin, stick force, slip velocity, whether it is
active), so the two ABs share every rule, with model A's.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit
from ...bearing.layout import ROW_SIZE
from ..common.hybrid import contact_table
from ..common.layout import (
    EV_AX,
    EV_AXIAL,
    EV_CYL_K,
    EV_FACE,
    EV_RADIAL_K,
    EV_RING_K,
    N_EVENT,
    O_CLEAR_K,
    O_DV_K,
    O_FF_K,
    O_FN_K,
    O_FZ,
    O_FZR,
    O_G_AX,
    O_G_CYL_K,
    O_G_FACE,
    O_G_RING_K,
    O_R_K,
    O_TE,
    O_TR_K,
    O_VE,
    ST_NAC,
    ST_NRC_K,
    ST_T_AC,
    ST_T_RC_K,
)
from ..common.physics import polar_kinematics
from ..common.station import fixed_ring
from .layout import (
    B_BD_K,
    B_SVZ,
    B_SZ,
    B_VZ,
    B_Z,
    MB_AC,
    MB_AX,
    MB_CYL_K,
    MB_FACE,
    MB_RC_K,
    MB_RING_K,
    N_ST,
    PB_AXIAL_LITERAL,
    PB_CLEAR_K,
    PB_GAP_A,
    PB_LOWER_ON,
    PB_ROW,
)
from .rhs import journal_in_bearing

# The friction interfaces: each station's cylinder (0 … N_ST − 1), the end face, each station's
# ring (N_ST + 1 + k), and the axial cylinder friction of all stations together.
N_IFACE = 2 * N_ST + 2
IF_FACE = N_ST
IF_AX = 2 * N_ST + 1


@njit(cache=True, borrowed=True, error_model="numpy")
def _station_on(k: int, p: np.ndarray) -> bool:
    return k == 0 or p[PB_LOWER_ON] == 1.0


@njit(cache=True, borrowed=True, error_model="numpy")
def _any_radial_contact(mode: np.ndarray, p: np.ndarray) -> bool:
    for k in range(N_ST):
        if _station_on(k, p) and mode[MB_RC_K[k]] == 1:
            return True
    return False


@njit(cache=True, borrowed=True, error_model="numpy")
def interface(
    i: int, y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray
) -> tuple[int, float, float, float, bool]:
    """(mode slot, stick margin, stick force, slip velocity, active) of interface ``i``
    (common.hybrid's hook)."""
    if i < N_ST:
        return (MB_CYL_K[i], o[O_G_CYL_K[i]], o[O_FF_K[i]], o[O_DV_K[i]],
                _station_on(i, p) and mode[MB_RC_K[i]] == 1 and o[O_FN_K[i]] > 0.0)
    if i == IF_FACE:
        return MB_FACE, o[O_G_FACE], o[O_TE], o[O_VE], mode[MB_AC] == 1 and o[O_FZ] > 0.0
    if i < IF_AX:
        k = i - N_ST - 1
        return (MB_RING_K[k], o[O_G_RING_K[k]], o[O_TR_K[k]], y[B_BD_K[k]],
                _station_on(k, p) and not fixed_ring(p, PB_ROW + k * ROW_SIZE))
    return (MB_AX, o[O_G_AX], o[O_FZR], y[B_VZ] - y[B_SVZ], _any_radial_contact(mode, p)
            and (p[PB_AXIAL_LITERAL] == 1.0 or mode[MB_AC] == 0))


# Per event: the interface of a stick/slip event; what a contact event switches.
_EVENT_INTERFACE = np.full(N_EVENT, IF_AX, dtype=np.int64)
_EVENT_INTERFACE[EV_FACE] = IF_FACE
for _k in range(N_ST):
    _EVENT_INTERFACE[EV_CYL_K[_k]] = _k
    _EVENT_INTERFACE[EV_RING_K[_k]] = N_ST + 1 + _k
_CONTACTS = contact_table(N_EVENT, {
    EV_AXIAL: (MB_AC, IF_FACE, ST_NAC, ST_T_AC, True),
    **{EV_RADIAL_K[k]: (MB_RC_K[k], k, ST_NRC_K[k], ST_T_RC_K[k], False) for k in range(N_ST)}})


@njit(cache=True, error_model="numpy")
def tables():
    """(interfaces, the axial one, event → interface, event → contact): common.hybrid's."""
    return N_IFACE, IF_AX, _EVENT_INTERFACE, _CONTACTS


HOOKS = {"interface": interface, "tables": tables}


@njit(cache=True, borrowed=True, error_model="numpy")
def event_values_b(y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray, g: np.ndarray) -> None:
    """The event functions (this runs twice per step; ``interface`` serves the rarer event
    handling). A station switched off has none (+1)."""
    ac = mode[MB_AC] == 1
    any_rc = False
    for k in range(N_ST):
        on = _station_on(k, p)
        rc = on and mode[MB_RC_K[k]] == 1
        any_rc = any_rc or rc
        dr = o[O_R_K[k]] - o[O_CLEAR_K[k]]  # the clearance with its thermal growth
        g[EV_RADIAL_K[k]] = (dr if rc else -dr) if on else 1.0
        m = mode[MB_CYL_K[k]]
        g[EV_CYL_K[k]] = (m * o[O_DV_K[k]] if m != 0 else o[O_G_CYL_K[k]]) if rc else 1.0
        m = mode[MB_RING_K[k]]
        g[EV_RING_K[k]] = ((m * y[B_BD_K[k]] if m != 0 else o[O_G_RING_K[k]])
                           if on and not fixed_ring(p, PB_ROW + k * ROW_SIZE) else 1.0)
    da = -(y[B_Z] - y[B_SZ] + p[PB_GAP_A])
    g[EV_AXIAL] = da if ac else -da
    m = mode[MB_FACE]
    g[EV_FACE] = (m * o[O_VE] if m != 0 else o[O_G_FACE]) if ac else 1.0
    m = mode[MB_AX]
    ax_on = any_rc and (p[PB_AXIAL_LITERAL] == 1.0 or not ac)
    g[EV_AX] = (m * (y[B_VZ] - y[B_SVZ]) if m != 0 else o[O_G_AX]) if ax_on else 1.0


@njit(cache=True, borrowed=True, error_model="numpy")
def contact_event_rates_b(y: np.ndarray, mode: np.ndarray, p: np.ndarray, gd: np.ndarray) -> None:
    """Model B's contact event rates: ṙ at each AB point, −ż at the end face (both relative to
    the bearing's housing), signed as g (0 for the other events)."""
    gd[:] = 0.0
    for k in range(N_ST):
        if not _station_on(k, p):
            continue
        x, yy, vx, vy = journal_in_bearing(y, p, k)
        rdot = polar_kinematics(x, yy, vx, vy)[3]
        gd[EV_RADIAL_K[k]] = rdot if mode[MB_RC_K[k]] == 1 else -rdot
    vz = y[B_VZ] - y[B_SVZ]
    gd[EV_AXIAL] = -vz if mode[MB_AC] == 1 else vz


@njit(cache=True, borrowed=True, error_model="numpy")
def contact_event_scales_b(p: np.ndarray, scale: np.ndarray) -> None:
    """Clearances and the axial gap of model B's contact events; 0 for the others."""
    scale[:] = 0.0
    scale[EV_AXIAL] = p[PB_GAP_A]
    for k in range(N_ST):
        if _station_on(k, p):
            scale[EV_RADIAL_K[k]] = p[PB_CLEAR_K[k]]
