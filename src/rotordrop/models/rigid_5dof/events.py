"""Model B: event functions and mode transitions, per AB (the rules of model A's events.py).

Events go from > 0 to ≤ 0: contact on/off by ±(r_k − c_k) and ±δ_a; a slipping interface by
its direction times its slip velocity; a stuck one by its stick margin. Each interface is
described once in ``_iface`` (mode slot, margin, stick force, slip velocity, whether it is
active), so the two ABs share every rule.
"""

from __future__ import annotations

import numpy as np
from numba import njit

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
from ..common.stick import ZERO_SLIP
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
from .rhs import ab_point, evaluate_b

N_IFACE = 6
IF_CYL, IF_CYL_L, IF_FACE, IF_RING, IF_RING_L, IF_AX = range(N_IFACE)


@njit(cache=True, error_model="numpy")
def _iface(i: int, y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray):
    """(mode slot, stick margin, stick force, slip velocity, active) of interface ``i``."""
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


@njit(cache=True, error_model="numpy")
def _iface_of_event(ev: int) -> int:
    if ev == EV_CYL:
        return IF_CYL
    if ev == EV_CYL_L:
        return IF_CYL_L
    if ev == EV_FACE:
        return IF_FACE
    if ev == EV_RING:
        return IF_RING
    if ev == EV_RING_L:
        return IF_RING_L
    return IF_AX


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
def _sign(v: float) -> int:
    return 1 if v > 0.0 else (-1 if v < 0.0 else 0)


@njit(cache=True, error_model="numpy")
def _try_stick_b(i: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
                 o: np.ndarray, work: np.ndarray, velocity: float) -> None:
    slot = _iface(i, y, mode, p, o)[0]
    mode[slot] = 0
    evaluate_b(t, y, mode, p, dy, o, work)
    _, margin, force, _, _ = _iface(i, y, mode, p, o)
    if margin > 0.0:
        return
    s = -_sign(force)
    if s == 0:
        s = _sign(velocity) if velocity != 0.0 else 1
    mode[slot] = s


@njit(cache=True, error_model="numpy")
def _contact_onset(i: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray,
                   dy: np.ndarray, o: np.ndarray, work: np.ndarray, stick_velocity: float) -> None:
    """A new contact starts its friction in stick if slow enough, else slipping its way."""
    vel = _iface(i, y, mode, p, o)[3]
    if abs(vel) < stick_velocity:
        _try_stick_b(i, t, y, mode, p, dy, o, work, vel)
    else:
        mode[_iface(i, y, mode, p, o)[0]] = _sign(vel)


@njit(cache=True, error_model="numpy")
def apply_event_b(
    ev: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
    o: np.ndarray, work: np.ndarray, stick_velocity: float, stats: np.ndarray,
) -> None:
    """Change the mode for event ``ev`` located at (t, y), counting contact onsets in ``stats``."""
    evaluate_b(t, y, mode, p, dy, o, work)
    vz = y[B_VZ]
    if ev == EV_RADIAL or ev == EV_RADIAL_L:
        upper = ev == EV_RADIAL
        slot = MB_RC if upper else MB_RC_L
        if mode[slot] == 1:
            mode[slot] = 0
        else:
            mode[slot] = 1
            n_i, t_i = (ST_NRC, ST_T_RC) if upper else (ST_NRC_L, ST_T_RC_L)
            stats[n_i] += 1.0
            if stats[t_i] < 0.0:
                stats[t_i] = t
            evaluate_b(t, y, mode, p, dy, o, work)
            _contact_onset(IF_CYL if upper else IF_CYL_L, t, y, mode, p, dy, o, work,
                           stick_velocity)
            mode[MB_AX] = _sign(vz) if vz != 0.0 else 1
    elif ev == EV_AXIAL:
        if mode[MB_AC] == 1:
            mode[MB_AC] = 0
            any_rc = mode[MB_RC] == 1 or mode[MB_RC_L] == 1
            if abs(vz) < stick_velocity and any_rc:
                evaluate_b(t, y, mode, p, dy, o, work)
                _try_stick_b(IF_AX, t, y, mode, p, dy, o, work, vz)
            else:
                mode[MB_AX] = _sign(vz) if vz != 0.0 else 1
        else:
            mode[MB_AC] = 1
            stats[ST_NAC] += 1.0
            if stats[ST_T_AC] < 0.0:
                stats[ST_T_AC] = t
            evaluate_b(t, y, mode, p, dy, o, work)
            _contact_onset(IF_FACE, t, y, mode, p, dy, o, work, stick_velocity)
    else:
        i = _iface_of_event(ev)
        slot, _, _, vel, _ = _iface(i, y, mode, p, o)
        if mode[slot] != 0:
            _try_stick_b(i, t, y, mode, p, dy, o, work, -mode[slot] * 1.0)
        else:
            _try_stick_b(i, t, y, mode, p, dy, o, work, vel)
    settle_modes_b(t, y, mode, p, dy, o, work)


@njit(cache=True, error_model="numpy")
def settle_modes_b(t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
                   o: np.ndarray, work: np.ndarray) -> None:
    """Release stuck interfaces whose bound is violated; turn slip directions that oppose
    the actual slip velocity (model A's settle_modes, per AB)."""
    settled_other = False
    for _ in range(12):
        evaluate_b(t, y, mode, p, dy, o, work)
        changed = False
        for i in range(N_IFACE):
            slot, _, _, vel, _ = _iface(i, y, mode, p, o)
            if mode[slot] != 0 and mode[slot] * vel < -1e-9:
                mode[slot] = _sign(vel)
                changed = True
        if changed:
            settled_other = True
            continue
        for i in range(N_IFACE):
            slot, margin, force, _, act = _iface(i, y, mode, p, o)
            if act and mode[slot] == 0 and margin < 0.0:
                s = -_sign(force)
                mode[slot] = s if s != 0 else 1
                changed = True
                break
        if changed:
            settled_other = True
            continue
        # Zero-speed slips take their direction from the forces: ask again once a coupled
        # interface has changed in this settling (model A's settle_modes).
        if not settled_other:
            return
        for i in range(N_IFACE):
            slot, _, _, vel, act = _iface(i, y, mode, p, o)
            if act and mode[slot] != 0 and abs(vel) < ZERO_SLIP:
                before = mode[slot]
                _try_stick_b(i, t, y, mode, p, dy, o, work, vel)
                if mode[slot] != before:
                    changed = True
                    break
        if not changed:
            return


@njit(cache=True, error_model="numpy")
def turn_slip_b(
    ev: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
    o: np.ndarray, work: np.ndarray, stick_velocity: float,
) -> bool:
    """Model B's ``events.turn_slip``: the interface's slip direction from its slip velocity."""
    evaluate_b(t, y, mode, p, dy, o, work)
    slot, _, _, vel, _ = _iface(_iface_of_event(ev), y, mode, p, o)
    if mode[slot] == 0 or mode[slot] * vel >= 0.0 or abs(vel) <= stick_velocity:
        return False
    mode[slot] = 1 if vel > 0.0 else -1
    settle_modes_b(t, y, mode, p, dy, o, work)
    return True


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
