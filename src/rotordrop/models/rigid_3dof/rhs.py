"""Model A right-hand side with hybrid stick/slip friction (model.md §2, §5-§7).

``evaluate`` fills the state derivative and the observables for one state and one discrete
mode. Within a mode the right-hand side is smooth; the integrator switches modes only at
located events. Interfaces in stick get their friction from the reduced rotor + ring equations
(model.md §6.2): every acceleration is linear in the unknown friction force F_f, end-face
torque T_e and ring torque T_r, so the stick constraints form a small symmetric positive
definite system (the constraint Jacobian times the inverse mass times its transpose),
solved here in closed form by Gaussian elimination on at most three unknowns.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit
from ..common.layout import (
    MD_AC,
    MD_AX,
    MD_CYL,
    MD_FACE,
    MD_RC,
    MD_RING,
    O_AD,
    O_CLEAR,
    O_DA,
    O_DR,
    O_DV,
    O_FF,
    O_FN,
    O_FN_EL,
    O_FZ,
    O_FZR,
    O_G_AX,
    O_G_CYL,
    O_G_FACE,
    O_G_RING,
    O_IN_CONTACT,
    O_IN_RC,
    O_KA,
    O_KR,
    O_PRELOAD,
    O_QMAX,
    O_R,
    O_TCONTACT,
    O_TE,
    O_TIE,
    O_TR,
    O_VALID,
    O_VALID_K,
    O_VE,
    P_AXIAL_LITERAL,
    P_BREAKAWAY,
    P_C_D,
    P_CLEAR,
    P_CTF,
    P_FACE_LATERAL,
    P_GAP_A,
    P_GRAV,
    P_GYRO,
    P_HYST,
    P_J_IR,
    P_JP,
    P_M_E,
    P_MASS,
    P_MU,
    P_MU_S,
    P_PAIR,
    P_R_E,
    P_R_I,
    P_R_J,
    P_ROW,
    P_TAU_B,
    P_U,
    P_U_PHASE,
    S_AL,
    S_BD,
    S_BE,
    S_EAX,
    S_ECYL,
    S_EDAMP,
    S_EFACE,
    S_ERING,
    S_OM,
    S_TH,
    S_VX,
    S_VY,
    S_VZ,
    S_WEL,
    S_WU,
    S_X,
    S_Y,
    S_Z,
    TH_P_A,
    TH_Y_A,
    TP_ON,
)
from ..common.physics import (
    axial_cylinder_friction,
    coulomb_slip_force,
    face_slip_velocity,
    lateral_acceleration_model_a,
    sopanen_damped_force,
    unbalance_force,
)
from ..common.station import fixed_ring, station
from ..common.stick import solve_stick
from ..common.thermal import thermal_growth, thermal_rates

W_A, W_B, W_LAM, W_STUCK = 0, 9, 12, 15  # the stick system's place in ``work``


@njit(cache=True, borrowed=True, error_model="numpy")
def evaluate(
    t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray, o: np.ndarray,
    work: np.ndarray,
) -> None:
    """State derivative ``dy`` and observables ``o`` of model A at (t, y) in ``mode``."""
    x = y[S_X]
    yy = y[S_Y]
    vx = y[S_VX]
    vy = y[S_VY]
    vz = y[S_VZ]
    Om = y[S_OM]
    bd = y[S_BD]
    M_e = p[P_M_E]
    m = p[P_MASS]
    Jp = p[P_JP]
    J_ir = p[P_J_IR]
    R_j = p[P_R_J]
    R_i = p[P_R_I]
    R_e = p[P_R_E]
    mu = p[P_MU]
    mu_s = p[P_MU_S]
    hyst = p[P_HYST]
    tau = p[P_TAU_B]
    # The clearance and the pair's preload with the station's thermal growth (0 without).
    thermal = p[TH_P_A + TP_ON] == 1.0
    if thermal:
        dc, dAr, dAa, dSG, approach = thermal_growth(y, TH_Y_A, p, TH_P_A)
        c = p[P_CLEAR] + dc
    else:
        dAr = dAa = dSG = approach = 0.0
        c = p[P_CLEAR]
    lateral_face = p[P_FACE_LATERAL] == 1.0

    # ---- the AB station: kinematics, bearing forces, ring torques (model.md §1-§5, §7) --------
    da = -(y[S_Z] + p[P_GAP_A])
    da_c = da if da > 0.0 else 0.0
    (nx, ny, r, rdot, _, alpha_dot, dv, Fn, Fn_el, kr, qmax, T_run, T_break, valid,
     Fz_el) = station(x, yy, vx, vy, Om, bd, mode[MD_RING] == 0, True, da_c, True, R_j, R_i, c,
                      p[P_C_D], p[P_CTF], p[P_BREAKAWAY], p[P_PAIR] == 1.0, p, P_ROW, dAr,
                      dAa, dSG)
    tx = -ny
    ty = nx
    dr = r - c
    dr_c = dr if dr > 0.0 else 0.0
    Fz, ka = sopanen_damped_force(Fz_el, da_c, -vz, p[P_C_D])

    # ---- external forces ------------------------------------------------------------------
    Fux, Fuy = unbalance_force(p[P_U], Om, y[S_TH] + p[P_U_PHASE])
    Fu_t = Fux * tx + Fuy * ty
    G = p[P_GYRO] * Om

    # ---- friction: velocities, normal loads -------------------------------------------------------
    ve = face_slip_velocity(R_e, Om, bd)
    in_radial = mode[MD_RC] == 1 and Fn > 0.0
    in_axial = mode[MD_AC] == 1 and Fz > 0.0
    N_cyl = Fn
    if lateral_face and Fz > 0.0:
        N_cyl = Fn + Fz  # literal reading: face friction acts like cylinder friction
        in_radial = True

    # ---- unknowns λ = (F_f, T_e, T_r) and the stick system (model.md §6.2, §7.3) ----------------
    # In work: A (3×3, row-major) at W_A, b at W_B, λ at W_LAM, the stuck flags at W_STUCK.
    # A bushing has no ring: its sleeve is the housing's, the ring's terms drop out.
    fr = not fixed_ring(p, P_ROW)
    inv_ir = 1.0 / J_ir if fr else 0.0
    work[W_A + 0] = 1.0 / M_e + R_j * R_j / Jp + R_i * R_i * inv_ir
    work[W_A + 1] = R_j / Jp + R_i * inv_ir
    work[W_A + 2] = -R_i * inv_ir
    work[W_A + 3] = work[W_A + 1]
    work[W_A + 4] = 1.0 / Jp + inv_ir
    work[W_A + 5] = -inv_ir
    work[W_A + 6] = work[W_A + 2]
    work[W_A + 7] = work[W_A + 5]
    work[W_A + 8] = inv_ir if fr else 1.0  # a bushing's: never stuck
    # Constraint rates with zero friction, and their Baumgarte targets.
    work[W_B + 0] = -dv / tau - ((Fu_t + G * rdot) / M_e - rdot * alpha_dot if r > 1e-3 * c
                                  else 0.0)
    work[W_B + 1] = -(Om - bd) / tau
    work[W_B + 2] = -bd / tau

    cyl = mode[MD_CYL]
    face = mode[MD_FACE]
    ring = mode[MD_RING]
    work[W_STUCK + 0] = 1.0 if (in_radial and cyl == 0) else 0.0
    work[W_STUCK + 1] = 1.0 if (in_axial and not lateral_face and face == 0) else 0.0
    work[W_STUCK + 2] = 1.0 if (ring == 0 and fr) else 0.0
    work[W_LAM + 0] = coulomb_slip_force(mu, N_cyl, cyl) if (in_radial and cyl != 0) else 0.0
    work[W_LAM + 1] = (
        coulomb_slip_force(mu, Fz * R_e, face) if (in_axial and not lateral_face and face != 0)
        else 0.0
    )
    work[W_LAM + 2] = -T_run * ring if (ring != 0 and fr) else 0.0
    if work[W_STUCK + 0] + work[W_STUCK + 1] + work[W_STUCK + 2] > 0.0:
        solve_stick(work, W_A, W_B, W_LAM, W_STUCK, 3)
    Ff = work[W_LAM + 0]
    Te = work[W_LAM + 1]
    Tr = work[W_LAM + 2]

    # Stick margins: bound (with hysteresis) minus the stick force; negative means slip.
    o[O_G_CYL] = mu_s * N_cyl * (1.0 + hyst) - abs(Ff)
    o[O_G_FACE] = mu_s * Fz * R_e * (1.0 + hyst) - abs(Te)
    o[O_G_RING] = T_break * (1.0 + hyst) - abs(Tr)

    # ---- axial friction at the cylinder (model.md §6.3) ---------------------------------------
    axial_active = in_radial and (p[P_AXIAL_LITERAL] == 1.0 or mode[MD_AC] == 0)
    Fzr, o[O_G_AX] = axial_cylinder_friction(axial_active, mode[MD_AX], m, vz, p[P_GRAV], Fz,
                                             tau, Fn, mu, mu_s, hyst, 0.0, 0.0)

    # ---- equations of motion (model.md Eq. 2.2, 2.4-2.6, 2.8) ---------------------------------
    Fx = -Fn * nx + Ff * tx + Fux
    Fy = -Fn * ny + Ff * ty + Fuy
    ax, ay = lateral_acceleration_model_a(Fx, Fy, vx, vy, M_e, G)
    dy[S_X] = vx
    dy[S_Y] = vy
    dy[S_Z] = vz
    dy[S_VX] = ax
    dy[S_VY] = ay
    dy[S_VZ] = (-m * p[P_GRAV] + Fz + Fzr) / m
    dy[S_TH] = Om
    dy[S_OM] = (R_j * Ff + Te) / Jp
    dy[S_BE] = bd
    dy[S_BD] = (-R_i * Ff - Te + Tr) * inv_ir
    dy[S_AL] = alpha_dot
    dy[S_ECYL] = -Ff * dv
    dy[S_EAX] = -Fzr * vz
    dy[S_EFACE] = -Te * (Om - bd)
    dy[S_ERING] = -Tr * bd
    dy[S_EDAMP] = (Fn - Fn_el) * rdot - (Fz - Fz_el) * vz
    dy[S_WU] = Fux * vx + Fuy * vy
    dy[S_WEL] = Fn_el * rdot - Fz_el * vz
    # The station's heat: the rub's (cylinder, axial, face) and the bearing's own (ring
    # torque, contact damping), the dissipation paths' rates above (model.md §12.2).
    if thermal:
        thermal_rates(y, TH_Y_A, p, TH_P_A, dy[S_ECYL] + dy[S_EAX] + dy[S_EFACE],
                      dy[S_ERING] + dy[S_EDAMP], dy)

    o[O_FN] = Fn
    o[O_FN_EL] = Fn_el
    o[O_FF] = Ff
    o[O_FZ] = Fz
    o[O_FZR] = Fzr
    o[O_TE] = Te
    o[O_TR] = Tr
    o[O_TIE] = T_run
    o[O_DR] = dr_c
    o[O_DA] = da_c
    o[O_DV] = dv
    o[O_VE] = ve
    o[O_R] = r
    o[O_AD] = alpha_dot
    o[O_QMAX] = qmax
    o[O_VALID] = valid
    for k in range(1, len(O_VALID_K)):  # the later stations' slots (model B's): in range
        o[O_VALID_K[k]] = 1.0
    o[O_KR] = kr
    o[O_KA] = ka
    o[O_CLEAR] = c
    o[O_PRELOAD] = approach
    # Step cap of the integrator: a fraction of the local contact period (model.md §8.1).
    in_contact = mode[MD_RC] == 1 or mode[MD_AC] == 1
    # The integrator takes 2π√ of the smallest mass/stiffness ratio once per step.
    tc = 0.0
    if in_contact:
        if kr > 0.0:
            tc = M_e / kr
        if ka > 0.0:
            ta = m / ka
            tc = ta if tc == 0.0 else min(tc, ta)
    o[O_TCONTACT] = tc
    o[O_IN_CONTACT] = 1.0 if in_contact else 0.0
    o[O_IN_RC] = 1.0 if mode[MD_RC] == 1 else 0.0
