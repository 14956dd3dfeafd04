"""One auxiliary-bearing station: what the rotor's journal does to its AB, computed once for
every model (a model calls it per station and adds the forces to its own equations).

From the AB-plane point of the journal (position, velocity) and the states the station owns
(its inner-ring speed, whether the ring is stuck), it gives the contact kinematics, the
bearing's elastic load from the internal load model (Sjövall per row, a duplex pair as two
rows), the damped normal force (Sopanen & Mikkola 2003), the sliding velocity (model.md
Eq. 3.3), the running and breakaway ring torques T_IE = c_Tf T (model.md §7.1-7.2) and whether
the bearing model is within its range of validity.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit
from ...bearing.bushing_law import bushing_force, bushing_limit_load
from ...bearing.layout import (
    R_BH1,
    R_BH2,
    R_BL,
    R_BPLIM,
    R_KIND,
    R_KN,
    R_PD,
    R_Q_LIMIT,
    R_SG_LIMIT,
    R_Z,
)
from ...bearing.loads import pair_forces, row_forces_sjovall
from ...bearing.roller import roller_radial_force
from ...bearing.roller_bearing import LINE_EXPONENT
from .physics import (
    polar_kinematics,
    ring_friction_torque,
    sliding_velocity,
    sopanen_damped_force,
    sopanen_force_ratio,
)


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def fixed_ring(p: np.ndarray, row: int) -> bool:
    """True for a bearing with no ring to spin up (a bushing, model.md §15): its bore is the
    housing's, so the ring's state stays at rest and its torques vanish."""
    return p[row + R_KIND] == 2.0


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def bearing_load(
    dr: float, da: float, p: np.ndarray, row: int, pair: bool, dAr: float = 0.0,
    dAa: float = 0.0, dSG: float = 0.0,
) -> tuple[float, float, float, float, float, float, float]:
    """(F_r, F_a, F_rA, F_aA, F_rB, F_aB, Q_max) of an AB deflected by dr radially and da
    axially (both clipped at 0): a single row, or a back-to-back pair of rows A and B, whose
    rows' thermal growth (model.md §12.4: ``dAr``, ``dAa``, ``dSG``) may load them with no
    deflection at all (a preload)."""
    if p[row + R_KIND] == 1.0:  # a cylindrical roller bearing: radial only (model.md §14)
        # dr is beyond the journal's play, which includes P_d/2: the ring's deflection δ_r
        # adds it back
        fr, q = roller_radial_force(dr + 0.5 * p[row + R_PD], p[row + R_KN], p[row + R_Z],
                                    p[row + R_PD]) if dr > 0.0 else (0.0, 0.0)
        return fr, 0.0, fr, 0.0, 0.0, 0.0, q
    if pair and (dAr != 0.0 or dAa != 0.0 or dSG != 0.0):
        return pair_forces(dr, da, p, row, 0, dAr, dAa, dSG)
    if dr <= 0.0 and da <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    if pair:
        return pair_forces(dr, da, p, row, 0)
    fr, fa, q = row_forces_sjovall(dr, da, p, row)
    return fr, fa, fr, fa, 0.0, 0.0, q


# Inlined where it is called: a call returning fifteen values costs a model-A run ~10 %.
@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def station(
    x: float, yy: float, vx: float, vy: float, spin_speed: float, ring_speed: float,
    ring_stuck: bool, active: bool, da_c: float, carries_axial: bool, journal_radius: float,
    ring_radius: float, clearance: float, c_d: float, ctf: float, breakaway: float, pair: bool,
    p: np.ndarray, row: int, dAr: float = 0.0, dAa: float = 0.0, dSG: float = 0.0,
) -> tuple[float, ...]:
    """The station's contact at the journal point (x, y) moving at (vx, vy).

    ``da_c``: the axial deflection of the end face (clipped at 0), taken by this station's
    bearing when ``carries_axial``; ``row``: offset of its bearing row block in ``p``. An
    inactive station (a lower AB switched off) gives the kinematics and no force.
    ``clearance`` is the journal's play: the station's clearance (plus half a roller
    bearing's internal clearance, model.md §14) with its thermal growth, ``dAr``, ``dAa``, ``dSG``
    the growth of its rows' groove geometry (0 without a thermal network; model.md §12.4).

    Returns (n_x, n_y, r, ṙ, r α̇, α̇, Δv, F_n, F_n,el, k_r, Q_max, T_run, T_break, valid,
    F_z,el): the unit normal, eccentricity, radial rate, tangential speed and whirl speed of
    the point, the sliding velocity, the damped and elastic normal force and the linearised
    radial stiffness, the largest ball load, the ring torques (breakaway only while the ring is
    stuck), 1.0 while within the bearing model's range, and the elastic axial force on the end
    face.
    """
    r, nx, ny, rdot, r_ad = polar_kinematics(x, yy, vx, vy)
    ad = r_ad / r if r > 1e-3 * clearance else 0.0
    dv = sliding_velocity(r_ad, journal_radius, spin_speed, ring_radius, ring_speed)
    fn = 0.0
    Fn = 0.0
    kr = 0.0
    q = 0.0
    T_run = 0.0
    T_brk = 0.0
    valid = 1.0
    fz_el = 0.0
    if active:
        dr = r - clearance
        dr_c = dr if dr > 0.0 else 0.0
        da_k = da_c if carries_axial else 0.0
        bush = fixed_ring(p, row)
        kb = 0.0
        if bush:  # a bushing: the conforming cylinders' law (model.md §15), one contact
            fn, kb = bushing_force(dr_c, p[row + R_BL], journal_radius, ring_radius,
                                   p[row + R_BH1], p[row + R_BH2])
            fz = frA = faA = frB = faB = 0.0
            q = fn
        else:
            fn, fz, frA, faA, frB, faB, q = bearing_load(dr_c, da_k, p, row, pair, dAr, dAa,
                                                         dSG)
        # The end face transmits axial force only while it touches, and only as a push.
        if carries_axial and da_c > 0.0 and fz > 0.0:
            fz_el = fz
        # A roller's k: line contact's exponent on the most loaded roller's compression (dr_c,
        # beyond the play), as the balls' 3/2 (model.md §14)
        # A bushing's exponent is its law's local one, k δ/F, so that k is its tangent.
        n_k = ((kb * dr_c / fn if fn > 0.0 else 1.0) if bush else
               (LINE_EXPONENT if p[row + R_KIND] == 1.0 else 1.5))
        Fn, kr = sopanen_damped_force(fn, dr_c, rdot, c_d, n_k)
        if bush:
            if fn > bushing_limit_load(p[row + R_BPLIM], p[row + R_BL], journal_radius,
                                       ring_radius, p[row + R_BH1], p[row + R_BH2]):
                valid = 0.0
        elif q > p[row + R_Q_LIMIT] or dr_c > p[row + R_SG_LIMIT]:
            valid = 0.0
        # Each row carries its own share of the damped load (Palmgren per row, model.md §7.1).
        # (F_n / F_n,el, from the deflection alone: the torque need not wait for the load model)
        scale = sopanen_force_ratio(dr_c, rdot, c_d, n_k) if fn > 0.0 else 0.0
        pr = 1.0 if pair else 0.0
        T_run = 0.0 if bush else ring_friction_torque(ctf, ring_speed, frA * scale, faA,
                                                      frB * scale, faB, pr, p, row)
        if ring_stuck and not bush:
            T_brk = breakaway * ring_friction_torque(ctf, 0.0, frA * scale, faA, frB * scale, faB,
                                                     pr, p, row)
    if clearance <= 0.0:
        valid = 0.0  # grown shut: the journal seizes in its bore, which no contact here models
    return nx, ny, r, rdot, r_ad, ad, dv, Fn, fn, kr, q, T_run, T_brk, valid, fz_el
