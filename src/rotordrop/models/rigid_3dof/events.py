"""Event functions and mode transitions of the hybrid touchdown model (model.md §8.2-8.3).

These are model A's (model B's are in :mod:`.events_b`); the generic integrator reaches them
through the model's binding (:mod:`rotordrop.models.rigid_3dof`).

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
from numba import njit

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
from ..common.stick import ZERO_SLIP
from .rhs import evaluate


@njit(cache=True, error_model="numpy")
def event_values(y: np.ndarray, mode: np.ndarray, p: np.ndarray, o: np.ndarray, g: np.ndarray) -> None:
    """Fill ``g`` (length N_EVENT) from the state, mode and observables at one point."""
    dr = o[O_R] - p[P_CLEAR]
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
    g[EV_RING] = mode[MD_RING] * y[S_BD] if mode[MD_RING] != 0 else o[O_G_RING]
    for k in range(N_EVENT_A, N_EVENT):
        g[k] = 1.0  # the lower-bearing events of model B never fire here


@njit(cache=True, error_model="numpy")
def _sign(v: float) -> int:
    return 1 if v > 0.0 else (-1 if v < 0.0 else 0)


@njit(cache=True, error_model="numpy")
def _try_stick(
    k: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
    o: np.ndarray, work: np.ndarray, velocity: float,
) -> None:
    """Enter stick on interface ``k`` if its stick force is within the bound, else slip."""
    mode[k] = 0
    evaluate(t, y, mode, p, dy, o, work)
    if k == MD_CYL:
        margin, force = o[O_G_CYL], o[O_FF]
    elif k == MD_FACE:
        margin, force = o[O_G_FACE], o[O_TE]
    elif k == MD_RING:
        margin, force = o[O_G_RING], o[O_TR]
    else:
        margin, force = o[O_G_AX], o[O_FZR]
    if margin > 0.0:
        return
    # The bound cannot hold it: slip in the direction the stick force could not prevent.
    s = -_sign(force)
    if s == 0:
        s = _sign(velocity) if velocity != 0.0 else 1
    mode[k] = s


@njit(cache=True, error_model="numpy")
def _interface(ev: int, y: np.ndarray, o: np.ndarray) -> tuple[int, float]:
    """(mode slot, slip velocity) of the friction interface of event ``ev``."""
    if ev == EV_FACE:
        return MD_FACE, o[O_VE]
    if ev == EV_RING:
        return MD_RING, y[S_BD]
    if ev == EV_AX:
        return MD_AX, y[S_VZ]
    return MD_CYL, o[O_DV]


@njit(cache=True, error_model="numpy")
def turn_slip(
    ev: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
    o: np.ndarray, work: np.ndarray, stick_velocity: float,
) -> bool:
    """If the interface of event ``ev`` slips faster than ``stick_velocity`` against its mode's
    direction, turn the mode to the actual direction (and settle the others); False otherwise.

    A slip direction chosen at a release can turn out wrong once coupled interfaces change;
    sticking it there (the ordinary event) would hold a slip of centimetres per second."""
    evaluate(t, y, mode, p, dy, o, work)
    k, vel = _interface(ev, y, o)
    if mode[k] == 0 or mode[k] * vel >= 0.0 or abs(vel) <= stick_velocity:
        return False
    mode[k] = _sign(vel)
    settle_modes(t, y, mode, p, dy, o, work)
    return True


@njit(cache=True, error_model="numpy")
def apply_event(
    ev: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
    o: np.ndarray, work: np.ndarray, stick_velocity: float, stats: np.ndarray,
) -> None:
    """Change the mode for event ``ev`` located at (t, y), counting contact onsets in ``stats``."""
    evaluate(t, y, mode, p, dy, o, work)
    if ev == EV_RADIAL:
        if mode[MD_RC] == 1:
            mode[MD_RC] = 0
        else:
            mode[MD_RC] = 1
            stats[ST_NRC] += 1.0
            if stats[ST_T_RC] < 0.0:
                stats[ST_T_RC] = t
            dv = o[O_DV]
            if abs(dv) < stick_velocity:
                _try_stick(MD_CYL, t, y, mode, p, dy, o, work, dv)
            else:
                mode[MD_CYL] = _sign(dv)
            vz = y[S_VZ]
            mode[MD_AX] = _sign(vz) if vz != 0.0 else 1
    elif ev == EV_AXIAL:
        if mode[MD_AC] == 1:
            mode[MD_AC] = 0
            # The axial cylinder friction takes over from the face: slip the way z moves.
            vz = y[S_VZ]
            if abs(vz) < stick_velocity and mode[MD_RC] == 1:
                _try_stick(MD_AX, t, y, mode, p, dy, o, work, vz)
            else:
                mode[MD_AX] = _sign(vz) if vz != 0.0 else 1
        else:
            mode[MD_AC] = 1
            stats[ST_NAC] += 1.0
            if stats[ST_T_AC] < 0.0:
                stats[ST_T_AC] = t
            ve = o[O_VE]
            if abs(ve) < stick_velocity:
                _try_stick(MD_FACE, t, y, mode, p, dy, o, work, ve)
            else:
                mode[MD_FACE] = _sign(ve)
    else:
        k, vel = _interface(ev, y, o)
        if mode[k] != 0:
            # Slip velocity reached zero: stick, or reverse if the bound cannot hold.
            _try_stick(k, t, y, mode, p, dy, o, work, -mode[k] * 1.0)
        else:
            # Stick bound exceeded: slip in the direction of the excess force.
            _try_stick(k, t, y, mode, p, dy, o, work, vel)
    settle_modes(t, y, mode, p, dy, o, work)


@njit(cache=True, error_model="numpy")
def settle_modes(
    t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray, o: np.ndarray,
    work: np.ndarray,
) -> None:
    """Make the modes consistent at (t, y) after a switch.

    Releases every stuck interface whose bound is already violated (a coupled stick change can
    do that), and turns a slipping interface whose slip velocity clearly opposes its assumed
    direction (an interface that just became active again) to the actual direction.
    """
    settled_other = False
    for _ in range(8):
        evaluate(t, y, mode, p, dy, o, work)
        changed = False
        vel = ((MD_CYL, o[O_DV], 1e-9), (MD_FACE, o[O_VE], 1e-9), (MD_RING, y[S_BD], 1e-9),
               (MD_AX, y[S_VZ], 1e-9))
        for k, v, small in vel:
            if mode[k] != 0 and mode[k] * v < -small:
                mode[k] = _sign(v)
                changed = True
        if changed:
            settled_other = True
            continue
        checks = ((MD_CYL, O_G_CYL, O_FF, mode[MD_RC] == 1 and o[O_FN] > 0.0),
                  (MD_FACE, O_G_FACE, O_TE, mode[MD_AC] == 1 and o[O_FZ] > 0.0),
                  (MD_RING, O_G_RING, O_TR, True),
                  (MD_AX, O_G_AX, O_FZR, mode[MD_RC] == 1))
        for k, gi, fi, active in checks:
            if active and mode[k] == 0 and o[gi] < 0.0:
                s = -_sign(o[fi])
                mode[k] = s if s != 0 else 1
                changed = True
                break
        if changed:
            settled_other = True
            continue
        # An interface slipping at (nearly) zero speed has only the forces to say which way it
        # goes; once a coupled interface has changed in this settling, ask it again (stick if
        # its bound holds). Without such a change its direction stands (no chatter).
        if not settled_other:
            return
        for i in range(4):  # checks and vel list the interfaces in the same order
            k, _, _, active = checks[i]
            v = vel[i][1]
            if active and mode[k] != 0 and abs(v) < ZERO_SLIP:
                before = mode[k]
                _try_stick(k, t, y, mode, p, dy, o, work, v)
                if mode[k] != before:
                    changed = True
                    break
        if not changed:
            return


@njit(cache=True, error_model="numpy")
def contact_event_rates(y: np.ndarray, mode: np.ndarray, p: np.ndarray, gd: np.ndarray) -> None:
    """Time derivatives of the contact event functions at ``y`` (the others are left at 0).

    With the values at both ends of a step they give a cubic Hermite estimate of a contact
    function inside the step, which finds a grazing double crossing (model.md §8.2).
    """
    gd[:] = 0.0
    rdot = polar_kinematics(y[S_X], y[S_Y], y[S_VX], y[S_VY])[3]
    gd[EV_RADIAL] = rdot if mode[MD_RC] == 1 else -rdot
    gd[EV_AXIAL] = -y[S_VZ] if mode[MD_AC] == 1 else y[S_VZ]


@njit(cache=True, error_model="numpy")
def contact_event_scales(p: np.ndarray, scale: np.ndarray) -> None:
    """The length each contact event function is measured against (clearance, axial gap); 0 for
    the events that are not contacts."""
    scale[:] = 0.0
    scale[EV_RADIAL] = p[P_CLEAR]
    scale[EV_AXIAL] = p[P_GAP_A]
