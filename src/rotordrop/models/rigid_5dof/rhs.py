"""Model B right-hand side: the free 5-DOF rigid rotor on upper and lower ABs (model.md Eq. 2.3).

Same physics per bearing as model A (bearing forces §4, Sopanen damping §5, Coulomb friction
in stick/slip §6, ring torque §7), applied at two AB points of a free rigid body:

    m ẍ0 = Q_x,   m ÿ0 = Q_y,   J_d ψ̈x + J_p Ω ψ̇y = M_x,   J_d ψ̈y − J_p Ω ψ̇x = M_y,

with a force F at signed height h contributing (F_x, F_y) to Q and (−h F_y, h F_x) to M. The
AB point k then has the mobility 1/m + h_k h_j / J_d to a force at point j, which is exactly
what the stick system needs: with λ = (F_f,u, F_f,l, T_e, T_r,u, T_r,l) every constrained slip
rate is linear in λ, A = J M⁻¹ Jᵀ is symmetric positive definite, and the stuck entries are
solved as in model A. With the centre of mass held laterally the 1/m terms vanish and the upper
AB obeys model A's Eq. 2.2 with M_e = J_d/l².
"""

from __future__ import annotations

import numpy as np
from numba import njit

from ...bearing.layout import ROW_SIZE
from ..common.layout import (
    O_AD,
    O_AD_L,
    O_DA,
    O_DR,
    O_DR_L,
    O_DV,
    O_DV_L,
    O_FF,
    O_FF_L,
    O_FN,
    O_FN_EL,
    O_FN_EL_L,
    O_FN_L,
    O_FZ,
    O_FZR,
    O_G_AX,
    O_G_CYL,
    O_G_CYL_L,
    O_G_FACE,
    O_G_RING,
    O_G_RING_L,
    O_IN_CONTACT,
    O_IN_RC,
    O_KA,
    O_KR,
    O_KR_L,
    O_QMAX,
    O_QMAX_L,
    O_R,
    O_R_L,
    O_TCONTACT,
    O_TE,
    O_TIE,
    O_TIE_L,
    O_TR,
    O_TR_L,
    O_VALID,
    O_VALID_L,
    O_VE,
)
from ..common.physics import (
    coulomb_slip_force,
    face_slip_velocity,
    sopanen_damped_force,
)
from ..common.station import station
from ..common.stick import solve_stick
from .layout import (
    B_AL,
    B_AL_L,
    B_BD,
    B_BD_L,
    B_BE,
    B_BE_L,
    B_EAX,
    B_ECYL,
    B_EDAMP,
    B_EFACE,
    B_ERING,
    B_OM,
    B_PX,
    B_PY,
    B_TH,
    B_VX0,
    B_VY0,
    B_VZ,
    B_WEL,
    B_WU,
    B_WX,
    B_WY,
    B_X0,
    B_Y0,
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
    PB_AXIAL_AT,
    PB_AXIAL_LITERAL,
    PB_BREAKAWAY,
    PB_BREAKAWAY_L,
    PB_C_D,
    PB_C_D_L,
    PB_CLEAR,
    PB_CLEAR_L,
    PB_COM_FIXED,
    PB_COS_COUPLE,
    PB_COS_STATIC,
    PB_CTF,
    PB_CTF_L,
    PB_E_STATIC,
    PB_GAP_A,
    PB_GRAV,
    PB_H_L,
    PB_H_U,
    PB_HYST,
    PB_J_IR,
    PB_J_IR_L,
    PB_JD,
    PB_JP,
    PB_LOWER_ON,
    PB_MASS,
    PB_MU,
    PB_MU_L,
    PB_MU_S,
    PB_MU_S_L,
    PB_PAIR,
    PB_PAIR_L,
    PB_R_E,
    PB_R_I,
    PB_R_I_L,
    PB_R_J,
    PB_ROW,
    PB_SIN_COUPLE,
    PB_SIN_STATIC,
    PB_TAU_B,
    PB_U_COUPLE,
)


@njit(cache=True, error_model="numpy")
def ab_offset(x0, y0, tilt_x, tilt_y, h: float):
    """The point at signed height h of a rigid rotor: (x0 + h ψy, y0 − h ψx) (model.md Eq. 1.1).

    Works on scalars (the kernel) and on arrays (the run file's AB-point channels) alike;
    with rates in place of positions it gives the point's velocity.
    """
    return x0 + h * tilt_y, y0 - h * tilt_x


@njit(cache=True, error_model="numpy")
def ab_point(y: np.ndarray, h: float) -> tuple[float, float, float, float]:
    """Position and velocity of the AB point at signed height h."""
    x, yy = ab_offset(y[B_X0], y[B_Y0], y[B_PX], y[B_PY], h)
    vx, vy = ab_offset(y[B_VX0], y[B_VY0], y[B_WX], y[B_WY], h)
    return x, yy, vx, vy


@njit(cache=True, error_model="numpy")
def _bearing(
    k: int, y: np.ndarray, mode: np.ndarray, p: np.ndarray, h: float, active: bool, da_c: float,
    ax_at: int, Om: float,
):
    """The station of AB ``k`` (0 upper, 1 lower) at signed height h: its parameters and
    states, handed to the one station function of every model."""
    up = k == 0
    x, yy, vx, vy = ab_point(y, h)
    (nx, ny, r, rdot, _, ad, dv, Fn, fn, kr, q, T_run, T_brk, valid, fz_el) = station(
        x, yy, vx, vy, Om, y[B_BD] if up else y[B_BD_L],
        (mode[MB_RING] if up else mode[MB_RING_L]) == 0, active, da_c, k == ax_at, p[PB_R_J],
        p[PB_R_I] if up else p[PB_R_I_L], p[PB_CLEAR] if up else p[PB_CLEAR_L],
        p[PB_C_D] if up else p[PB_C_D_L], p[PB_CTF] if up else p[PB_CTF_L],
        p[PB_BREAKAWAY] if up else p[PB_BREAKAWAY_L],
        (p[PB_PAIR] if up else p[PB_PAIR_L]) == 1.0, p, PB_ROW + k * ROW_SIZE)
    return nx, ny, r, rdot, ad, dv, Fn, fn, kr, q, T_run, T_brk, valid, fz_el


@njit(cache=True, error_model="numpy")
def evaluate_b(
    t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray, o: np.ndarray,
    work: np.ndarray,
) -> None:
    """State derivative ``dy`` and observables ``o`` of model B at (t, y) in ``mode``."""
    m = p[PB_MASS]
    Jd = p[PB_JD]
    Jp = p[PB_JP]
    inv_m = 0.0 if p[PB_COM_FIXED] == 1.0 else 1.0 / m
    R_j = p[PB_R_J]
    R_e = p[PB_R_E]
    hyst = p[PB_HYST]
    tau = p[PB_TAU_B]
    lower_on = p[PB_LOWER_ON] == 1.0
    ax_at = 1 if p[PB_AXIAL_AT] == 1.0 else 0
    Om = y[B_OM]
    vz = y[B_VZ]
    wx = y[B_WX]
    wy = y[B_WY]
    h0 = p[PB_H_U]
    h1 = p[PB_H_L]
    da = -(y[B_Z] + p[PB_GAP_A])
    da_c = da if da > 0.0 else 0.0
    (nx0, ny0, r0, rd0, ad0, dv0, Fn0, Fe0, kr0, q0, Tr0, Tb0, val0, fz0) = _bearing(
        0, y, mode, p, h0, True, da_c, ax_at, Om)
    (nx1, ny1, r1, rd1, ad1, dv1, Fn1, Fe1, kr1, q1, Tr1, Tb1, val1, fz1) = _bearing(
        1, y, mode, p, h1, lower_on, da_c, ax_at, Om)
    Fz_el = fz0 + fz1
    Fz, ka = sopanen_damped_force(Fz_el, da_c, -vz, p[PB_C_D] if ax_at == 0 else p[PB_C_D_L])

    in_rc0 = mode[MB_RC] == 1 and Fn0 > 0.0
    in_rc1 = lower_on and mode[MB_RC_L] == 1 and Fn1 > 0.0
    in_axial = mode[MB_AC] == 1 and Fz > 0.0

    # ---- free accelerations (all friction λ = 0) -------------------------------------------------
    # One sine and cosine of θ; the phases are rotated in with their stored cosines and sines.
    ct = np.cos(y[B_TH])
    st = np.sin(y[B_TH])
    O2 = Om * Om
    es = p[PB_E_STATIC] * O2
    Fsx = es * (ct * p[PB_COS_STATIC] - st * p[PB_SIN_STATIC])
    Fsy = es * (st * p[PB_COS_STATIC] + ct * p[PB_SIN_STATIC])
    # Couple unbalance: M_y − i M_x = U_c Ω² e^{i(θ + φ_c)}, the moment of an AB-plane
    # unbalance U at height l when U_c = U l (model A's Eq. 2.9).
    uc = p[PB_U_COUPLE] * O2
    Mcy = uc * (ct * p[PB_COS_COUPLE] - st * p[PB_SIN_COUPLE])
    Mcx = -uc * (st * p[PB_COS_COUPLE] + ct * p[PB_SIN_COUPLE])
    Qx0 = Fsx
    Qy0 = Fsy
    Mx0 = Mcx
    My0 = Mcy
    Qx0 += -Fn0 * nx0 - Fn1 * nx1
    Qy0 += -Fn0 * ny0 - Fn1 * ny1
    Mx0 += h0 * Fn0 * ny0 + h1 * Fn1 * ny1
    My0 += -h0 * Fn0 * nx0 - h1 * Fn1 * nx1
    ax0 = Qx0 * inv_m
    ay0 = Qy0 * inv_m
    apx = (Mx0 - Jp * Om * wy) / Jd
    apy = (My0 + Jp * Om * wx) / Jd

    # ---- stick system over λ = (F_f,u, F_f,l, T_e, T_r,u, T_r,l) ------------------------------
    A = work[60:85].reshape((5, 5))
    b = work[85:90]
    lam = work[90:95]
    stuck = work[95:100]
    for i in range(25):
        work[60 + i] = 0.0
    J_u = p[PB_J_IR]
    J_l = p[PB_J_IR_L]
    R_iu = p[PB_R_I]
    R_il = p[PB_R_I_L]
    txu, tyu = -ny0, nx0
    txl, tyl = -ny1, nx1
    mu_uu = inv_m + h0 * h0 / Jd
    mu_ll = inv_m + h1 * h1 / Jd
    mu_ul = inv_m + h0 * h1 / Jd
    A[0, 0] = mu_uu + R_j * R_j / Jp + R_iu * R_iu / J_u
    A[0, 1] = (txu * txl + tyu * tyl) * mu_ul + R_j * R_j / Jp
    A[0, 2] = R_j / Jp + (R_iu / J_u if ax_at == 0 else 0.0)
    A[0, 3] = -R_iu / J_u
    A[1, 1] = mu_ll + R_j * R_j / Jp + R_il * R_il / J_l
    A[1, 2] = R_j / Jp + (R_il / J_l if ax_at == 1 else 0.0)
    A[1, 4] = -R_il / J_l
    A[2, 2] = 1.0 / Jp + (1.0 / J_u if ax_at == 0 else 1.0 / J_l)
    A[2, 3] = -1.0 / J_u if ax_at == 0 else 0.0
    A[2, 4] = -1.0 / J_l if ax_at == 1 else 0.0
    A[3, 3] = 1.0 / J_u
    A[4, 4] = 1.0 / J_l
    for i in range(5):
        for j in range(i):
            A[i, j] = A[j, i]
    bd_a = y[B_BD] if ax_at == 0 else y[B_BD_L]
    # Free tangential rate of each AB point: t·a − ṙ α̇ (the turning of t).
    a0x, a0y = ax0 + h0 * apy, ay0 - h0 * apx
    a1x, a1y = ax0 + h1 * apy, ay0 - h1 * apx
    free0 = (a0x * txu + a0y * tyu - rd0 * ad0) if r0 > 1e-3 * p[PB_CLEAR] else 0.0
    free1 = (a1x * txl + a1y * tyl - rd1 * ad1) if r1 > 1e-3 * p[PB_CLEAR_L] else 0.0
    b[0] = -dv0 / tau - free0
    b[1] = -dv1 / tau - free1
    b[2] = -(Om - bd_a) / tau
    b[3] = -y[B_BD] / tau
    b[4] = -y[B_BD_L] / tau
    mu = p[PB_MU]
    mu_l = p[PB_MU_L]
    cyl0 = mode[MB_CYL]
    cyl1 = mode[MB_CYL_L]
    face = mode[MB_FACE]
    ring0 = mode[MB_RING]
    ring1 = mode[MB_RING_L]
    stuck[0] = 1.0 if (in_rc0 and cyl0 == 0) else 0.0
    stuck[1] = 1.0 if (in_rc1 and cyl1 == 0) else 0.0
    stuck[2] = 1.0 if (in_axial and face == 0) else 0.0
    stuck[3] = 1.0 if ring0 == 0 else 0.0
    stuck[4] = 1.0 if (lower_on and ring1 == 0) else 0.0
    lam[0] = coulomb_slip_force(mu, Fn0, cyl0) if (in_rc0 and cyl0 != 0) else 0.0
    lam[1] = coulomb_slip_force(mu_l, Fn1, cyl1) if (in_rc1 and cyl1 != 0) else 0.0
    lam[2] = coulomb_slip_force(mu if ax_at == 0 else mu_l, Fz * R_e, face) if (
        in_axial and face != 0) else 0.0
    lam[3] = -Tr0 * ring0 if ring0 != 0 else 0.0
    lam[4] = -Tr1 * ring1 if (lower_on and ring1 != 0) else 0.0
    if stuck[0] + stuck[1] + stuck[2] + stuck[3] + stuck[4] > 0.0:
        solve_stick(A, b, stuck, lam, 5)
    Ffu = lam[0]
    Ffl = lam[1]
    Te = lam[2]
    Tru = lam[3]
    Trl = lam[4]
    mu_s = p[PB_MU_S]
    mu_s_l = p[PB_MU_S_L]
    mu_s_a = mu_s if ax_at == 0 else mu_s_l
    o[O_G_CYL] = mu_s * Fn0 * (1.0 + hyst) - abs(Ffu)
    o[O_G_CYL_L] = mu_s_l * Fn1 * (1.0 + hyst) - abs(Ffl)
    o[O_G_FACE] = mu_s_a * Fz * R_e * (1.0 + hyst) - abs(Te)
    o[O_G_RING] = Tb0 * (1.0 + hyst) - abs(Tru)
    o[O_G_RING_L] = Tb1 * (1.0 + hyst) - abs(Trl)

    # ---- axial cylinder friction, both ABs together (model.md §6.3) -------------------------------
    any_rc = in_rc0 or in_rc1
    N_ax = (Fn0 if in_rc0 else 0.0) + (Fn1 if in_rc1 else 0.0)
    axial_active = any_rc and (p[PB_AXIAL_LITERAL] == 1.0 or mode[MB_AC] == 0)
    Fzr = 0.0
    o[O_G_AX] = 1.0
    if axial_active:
        if mode[MB_AX] == 0:
            Fzr = -m * vz / tau + m * p[PB_GRAV] - Fz
            o[O_G_AX] = mu_s * N_ax * (1.0 + hyst) - abs(Fzr)
        else:
            Fzr = coulomb_slip_force(mu, N_ax, mode[MB_AX])

    # ---- equations of motion (model.md Eq. 2.3-2.6) ------------------------------------------
    Qx = Fsx
    Qy = Fsy
    Mx = Mcx
    My = Mcy
    f0x = -Fn0 * nx0 - Ffu * ny0
    f0y = -Fn0 * ny0 + Ffu * nx0
    f1x = -Fn1 * nx1 - Ffl * ny1
    f1y = -Fn1 * ny1 + Ffl * nx1
    Qx += f0x + f1x
    Qy += f0y + f1y
    Mx += -h0 * f0y - h1 * f1y
    My += h0 * f0x + h1 * f1x
    Te_u = Te if ax_at == 0 else 0.0
    Te_l = Te if ax_at == 1 else 0.0
    dy[B_X0] = y[B_VX0]
    dy[B_Y0] = y[B_VY0]
    dy[B_PX] = wx
    dy[B_PY] = wy
    dy[B_VX0] = Qx * inv_m
    dy[B_VY0] = Qy * inv_m
    dy[B_WX] = (Mx - Jp * Om * wy) / Jd
    dy[B_WY] = (My + Jp * Om * wx) / Jd
    dy[B_Z] = vz
    dy[B_VZ] = (-m * p[PB_GRAV] + Fz + Fzr) / m
    dy[B_TH] = Om
    dy[B_OM] = (R_j * (Ffu + Ffl) + Te) / Jp
    dy[B_BE] = y[B_BD]
    dy[B_BD] = (-R_iu * Ffu - Te_u + Tru) / J_u
    dy[B_BE_L] = y[B_BD_L]
    dy[B_BD_L] = (-R_il * Ffl - Te_l + Trl) / J_l
    dy[B_AL] = ad0
    dy[B_AL_L] = ad1
    dy[B_ECYL] = -Ffu * dv0 - Ffl * dv1
    dy[B_EAX] = -Fzr * vz
    dy[B_EFACE] = -Te * (Om - bd_a)
    dy[B_ERING] = -Tru * y[B_BD] - Trl * y[B_BD_L]
    dy[B_EDAMP] = (Fn0 - Fe0) * rd0 + (Fn1 - Fe1) * rd1 - (Fz - Fz_el) * vz
    dy[B_WU] = Fsx * y[B_VX0] + Fsy * y[B_VY0] + Mcx * wx + Mcy * wy
    dy[B_WEL] = Fe0 * rd0 + Fe1 * rd1 - Fz_el * vz

    # ---- observables: the upper AB in model A's slots, the lower in the *_lower slots --------------
    o[O_FN] = Fn0
    o[O_FN_EL] = Fe0
    o[O_FF] = Ffu
    o[O_FZ] = Fz
    o[O_FZR] = Fzr
    o[O_TE] = Te
    o[O_TR] = Tru
    o[O_TIE] = Tr0
    o[O_DR] = max(r0 - p[PB_CLEAR], 0.0)
    o[O_DA] = da_c
    o[O_DV] = dv0
    o[O_VE] = face_slip_velocity(R_e, Om, bd_a)
    o[O_R] = r0
    o[O_AD] = ad0
    o[O_QMAX] = q0
    o[O_VALID] = val0
    o[O_VALID_L] = val1
    o[O_KR] = kr0
    o[O_KA] = ka
    o[O_FN_L] = Fn1
    o[O_FN_EL_L] = Fe1
    o[O_FF_L] = Ffl
    o[O_TR_L] = Trl
    o[O_TIE_L] = Tr1
    o[O_DR_L] = max(r1 - p[PB_CLEAR_L], 0.0) if lower_on else 0.0
    o[O_DV_L] = dv1
    o[O_R_L] = r1
    o[O_AD_L] = ad1
    o[O_QMAX_L] = q1
    o[O_KR_L] = kr1
    # Step cap: the smallest mass/stiffness ratio, each AB with its own effective mass 1/μ_kk.
    in_contact = mode[MB_RC] == 1 or mode[MB_AC] == 1 or (lower_on and mode[MB_RC_L] == 1)
    tc = 0.0
    if in_contact:
        if kr0 > 0.0:
            tc = 1.0 / (mu_uu * kr0)
        if kr1 > 0.0:
            t1 = 1.0 / (mu_ll * kr1)
            tc = t1 if tc == 0.0 else min(tc, t1)
        if ka > 0.0:
            ta = m / ka
            tc = ta if tc == 0.0 else min(tc, ta)
    o[O_TCONTACT] = tc
    o[O_IN_CONTACT] = 1.0 if in_contact else 0.0
    o[O_IN_RC] = 1.0 if (mode[MB_RC] == 1 or (lower_on and mode[MB_RC_L] == 1)) else 0.0
