"""The Jeffcott rotor's compiled functions: a disc of mass m on a massless shaft of stiffness k
and damping c, spinning at a constant Ω with unbalance U, that can rub on one rigid stator ring
at radial clearance δ (the classic rotor–stator rub model; Jeffcott 1919, Muszynska 2005
ch. 7). The ring contact is a linear spring k_c with Sopanen's damping and Coulomb friction
against the journal's surface speed; the contact and friction laws are the touchdown models'
(:mod:`rotordrop.models.common.physics`), not copies.

State: x, y, ẋ, ẏ, spin angle θ. Modes: the contact flag, the slip direction. Events: contact
on/off (±(r − δ)), the sliding velocity reaching zero (the friction turns).
"""

from __future__ import annotations

from ..._jit import njit
from ..common.physics import (
    coulomb_slip_force,
    polar_kinematics,
    sliding_velocity,
    sopanen_damped_force,
    unbalance_force,
)

# State, parameters, modes, observables, events, statistics (after the solver's own).
S_X, S_Y, S_VX, S_VY, S_TH = range(5)
N_STATE = 5
P_M, P_K, P_C, P_U, P_OMEGA, P_GRAV, P_CLEAR, P_KC, P_CD, P_MU, P_R = range(11)
N_PARAM = 11
MD_CONTACT, MD_SLIP = range(2)
(O_PERIOD, O_IN_CONTACT, O_FN, O_FF, O_R, O_DV, O_VALID) = range(7)
OBS_NAMES = ("contact_mass_stiffness", "in_contact", "normal_force", "friction_force",
             "eccentricity", "sliding_velocity", "valid")
N_OBS = len(OBS_NAMES)
EV_CONTACT, EV_SLIP = range(2)
N_EVENT = 2


@njit(cache=True, borrowed=True, error_model="numpy")
def rhs(t, y, mode, p, dy, o, work) -> None:
    """m ẍ + c ẋ + k x = F_unbalance + F_ring (+ gravity along −y)."""
    r, nx, ny, rdot, r_adot = polar_kinematics(y[S_X], y[S_Y], y[S_VX], y[S_VY])
    dv = sliding_velocity(r_adot, p[P_R], p[P_OMEGA], 0.0, 0.0)
    fn = 0.0
    kc = 0.0
    ff = 0.0
    if mode[MD_CONTACT] == 1:
        delta = max(r - p[P_CLEAR], 0.0)
        fn, kc = sopanen_damped_force(p[P_KC] * delta, delta, rdot, p[P_CD])
        ff = coulomb_slip_force(p[P_MU], fn, float(mode[MD_SLIP]))
    fux, fuy = unbalance_force(p[P_U], p[P_OMEGA], y[S_TH])
    # The ring pushes along −n; friction acts along the tangent t = (−n_y, n_x).
    fx = fux - p[P_K] * y[S_X] - p[P_C] * y[S_VX] - fn * nx - ff * ny
    fy = fuy - p[P_K] * y[S_Y] - p[P_C] * y[S_VY] - fn * ny + ff * nx - p[P_M] * p[P_GRAV]
    dy[S_X] = y[S_VX]
    dy[S_Y] = y[S_VY]
    dy[S_VX] = fx / p[P_M]
    dy[S_VY] = fy / p[P_M]
    dy[S_TH] = p[P_OMEGA]
    o[O_PERIOD] = p[P_M] / kc if kc > 0.0 else 0.0
    o[O_IN_CONTACT] = float(mode[MD_CONTACT])
    o[O_FN] = fn
    o[O_FF] = ff
    o[O_R] = r
    o[O_DV] = dv
    o[O_VALID] = 1.0


@njit(cache=True, borrowed=True, error_model="numpy")
def events(y, mode, p, o, g) -> None:
    dr = o[O_R] - p[P_CLEAR]
    g[EV_CONTACT] = dr if mode[MD_CONTACT] == 1 else -dr
    g[EV_SLIP] = mode[MD_SLIP] * o[O_DV] if mode[MD_CONTACT] == 1 else 1.0


@njit(cache=True, borrowed=True, error_model="numpy")
def event_rates(y, mode, p, gd) -> None:
    gd[:] = 0.0
    rdot = polar_kinematics(y[S_X], y[S_Y], y[S_VX], y[S_VY])[3]
    gd[EV_CONTACT] = rdot if mode[MD_CONTACT] == 1 else -rdot


@njit(cache=True, borrowed=True, error_model="numpy")
def event_scales(p, scale) -> None:
    scale[:] = 0.0
    scale[EV_CONTACT] = p[P_CLEAR]


@njit(cache=True, borrowed=True, error_model="numpy")
def _slip_direction(y, p) -> int:
    r_adot = polar_kinematics(y[S_X], y[S_Y], y[S_VX], y[S_VY])[4]
    return 1 if sliding_velocity(r_adot, p[P_R], p[P_OMEGA], 0.0, 0.0) >= 0.0 else -1


@njit(cache=True, borrowed=True, error_model="numpy")
def apply_event(ev, t, y, mode, p, dy, o, work, stick_velocity, stats, st_onsets, st_first) -> None:
    if ev == EV_CONTACT:
        mode[MD_CONTACT] = 1 - mode[MD_CONTACT]
        if mode[MD_CONTACT] == 1:
            stats[st_onsets] += 1.0
            if stats[st_first] < 0.0:
                stats[st_first] = t
            mode[MD_SLIP] = _slip_direction(y, p)
    else:
        mode[MD_SLIP] = -mode[MD_SLIP]  # no sticking on a rigid stator: the slip turns
    rhs(t, y, mode, p, dy, o, work)


@njit(cache=True, borrowed=True, error_model="numpy")
def turn_slip(ev, t, y, mode, p, dy, o, work, stick_velocity) -> bool:
    if ev != EV_SLIP or mode[MD_CONTACT] == 0:
        return False
    s = _slip_direction(y, p)
    if s == mode[MD_SLIP]:
        return False
    mode[MD_SLIP] = s
    return True


@njit(cache=True, borrowed=True, error_model="numpy")
def settle(t, y, mode, p, dy, o, work) -> None:
    mode[MD_SLIP] = _slip_direction(y, p)
