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

from ..._jit import njit
from ...bearing.layout import R_PD, ROW_SIZE
from ..common.layout import (
    N_TH_STATE,
    N_WORK,
    O_AD_K,
    O_ASUPF,
    O_CLEAR_K,
    O_DA,
    O_DR_K,
    O_DV_K,
    O_FF_K,
    O_FN_EL_K,
    O_FN_K,
    O_FZ,
    O_FZR,
    O_G_AX,
    O_G_CYL_K,
    O_G_FACE,
    O_G_RING_K,
    O_IN_CONTACT,
    O_IN_RC,
    O_KA,
    O_KR_K,
    O_PRELOAD_K,
    O_QMAX_K,
    O_R_K,
    O_SUPF_K,
    O_TCONTACT,
    O_TE,
    O_TIE_K,
    O_TR_K,
    O_VALID_K,
    O_VE,
    TP_ON,
)
from ..common.physics import (
    amb_decay,
    amb_force,
    axial_cylinder_friction,
    coulomb_slip_force,
    face_slip_velocity,
    sopanen_damped_force,
    spin_drag_torque,
    support_force,
)
from ..common.station import fixed_ring, station
from ..common.stick import solve_stick
from ..common.thermal import thermal_growth, thermal_rates
from .flexible import (
    amb_plane_force,
    flex_accelerate,
    flex_amb_forces,
    flex_equations,
    flex_forces,
    flex_mobility,
    flex_point,
)
from .layout import (
    B_AL_K,
    B_BD_K,
    B_BE_K,
    B_EAX,
    B_ECYL,
    B_EDAMP,
    B_EDRAG,
    B_EFACE,
    B_ERING,
    B_ESUP,
    B_OM,
    B_PX,
    B_PY,
    B_QX_J,
    B_QY_J,
    B_SVX_K,
    B_SVY_K,
    B_SVZ,
    B_SX_K,
    B_SY_K,
    B_SZ,
    B_TH,
    B_VX0,
    B_VY0,
    B_VZ,
    B_WAMB,
    B_WDRIVE,
    B_WEL,
    B_WU,
    B_WX,
    B_WY,
    B_X0,
    B_Y0,
    B_Z,
    MAX_FLEX_N,
    MB_AC,
    MB_AX,
    MB_CYL_K,
    MB_FACE,
    MB_RC_K,
    MB_RING_K,
    N_AMB_PLANES,
    N_ST,
    PB_AMB_BZ,
    PB_AMB_CZ,
    PB_AMB_FAIL_Z,
    PB_AMB_H_J,
    PB_AMB_KI_J,
    PB_AMB_KZ,
    PB_AMB_ON,
    PB_AMB_ON_J,
    PB_AMB_T_FAIL,
    PB_AMB_TAU,
    PB_ASUP_C,
    PB_ASUP_INV_M,
    PB_ASUP_K,
    PB_ASUP_ON,
    PB_AXIAL_AT,
    PB_AXIAL_LITERAL,
    PB_BREAKAWAY_K,
    PB_C_D_K,
    PB_CLEAR_K,
    PB_COM_FIXED,
    PB_COS_COUPLE,
    PB_COS_STATIC,
    PB_CTF_K,
    PB_DRAG_C1,
    PB_DRAG_C2,
    PB_DRAG_T0,
    PB_DRIVE_T,
    PB_E_STATIC,
    PB_FLEX,
    PB_GAP_A,
    PB_GRAV,
    PB_GRAV_X,
    PB_GRAV_Y,
    PB_H_K,
    PB_HYST,
    PB_J_IR_K,
    PB_JD,
    PB_JP,
    PB_LOWER_ON,
    PB_MASS,
    PB_MU_K,
    PB_MU_S_K,
    PB_PAIR_K,
    PB_R_E,
    PB_R_I_K,
    PB_R_J,
    PB_ROW,
    PB_SIN_COUPLE,
    PB_SIN_STATIC,
    PB_SUP_C_K,
    PB_SUP_GAP_K,
    PB_SUP_INV_M_K,
    PB_SUP_K3_K,
    PB_SUP_K_K,
    PB_SUP_ON_K,
    PB_TAU_B,
    PB_U_COUPLE,
    TH_P_B_K,
    TH_Y_B_K,
)


# Not borrowed: on arrays (the run file's channels) it makes new ones.
@njit(cache=True, error_model="numpy")
def ab_offset(x0, y0, tilt_x, tilt_y, h: float):
    """The point at signed height h of a rigid rotor: (x0 + h ψy, y0 − h ψx) (model.md Eq. 1.1).

    Works on scalars (the kernel) and on arrays (the run file's AB-point channels) alike;
    with rates in place of positions it gives the point's velocity.
    """
    return x0 + h * tilt_y, y0 - h * tilt_x


@njit(cache=True, borrowed=True, error_model="numpy")
def ab_point(y: np.ndarray, h: float) -> tuple[float, float, float, float]:
    """Position and velocity of the AB point at signed height h."""
    x, yy = ab_offset(y[B_X0], y[B_Y0], y[B_PX], y[B_PY], h)
    vx, vy = ab_offset(y[B_VX0], y[B_VY0], y[B_WX], y[B_WY], h)
    return x, yy, vx, vy


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def _journal_point(y: np.ndarray, p: np.ndarray, k: int, flex: bool
                   ) -> tuple[float, float, float, float]:
    if flex:  # a flexible rotor's station point (model flexible)
        x, yy, vx, vy = flex_point(y, p, k)
    else:
        x, yy, vx, vy = ab_point(y, p[PB_H_K[k]])
    return x - y[B_SX_K[k]], yy - y[B_SY_K[k]], vx - y[B_SVX_K[k]], vy - y[B_SVY_K[k]]


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def journal_in_bearing(y: np.ndarray, p: np.ndarray, k: int) -> tuple[float, float, float, float]:
    """Position and velocity of station k's journal point relative to its bearing's centre:
    the AB point less the support's displacement (0 at a rigidly mounted station)."""
    return _journal_point(y, p, k, p[PB_FLEX] == 1.0)


# The places of a station's values in the tuple ``_station_value`` returns (a tuple, held in
# registers: the same values in an array of ``work`` made an evaluation 19 % slower). The stick
# system over λ = (F_f,k …, T_e, T_r,k …) is in ``work``: its matrix, right-hand side, λ and
# stuck flags.
(W_NX, W_NY, W_R, W_RD, W_AD, W_DV, W_FN, W_FE, W_KR, W_Q, W_TR, W_TB, W_VAL, W_FZ, W_IN_RC,
 W_ACTIVE, W_CLEAR, W_PRE) = range(18)
N_LAMBDA = 2 * N_ST + 1
assert N_LAMBDA * (N_LAMBDA + 3) <= N_WORK, "model B's scratch exceeds N_WORK"
# After the stick system: a flexible rotor's modal forces and free accelerations.
W_FLEX_F = N_LAMBDA * (N_LAMBDA + 3)
W_FLEX_A = W_FLEX_F + MAX_FLEX_N
assert W_FLEX_A + MAX_FLEX_N <= N_WORK, "model flexible's scratch exceeds N_WORK"


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def _station_value(k: int, y: np.ndarray, mode: np.ndarray, p: np.ndarray, da_c: float,
                   ax_at: int, Om: float, flex: bool) -> tuple[float, ...]:
    """Station k's contact (the one station function of every model) at its AB point at signed
    height h_k, active unless it is a lower AB switched off: its values at the ``W_*`` places
    of a tuple. Inlined, so that k is a constant in each station's copy."""
    active = k == 0 or p[PB_LOWER_ON] == 1.0
    x, yy, vx, vy = _journal_point(y, p, k, flex)
    # The clearance and the pair's preload with the station's thermal growth (0 without).
    # A roller bearing's rollers take load only beyond half its internal clearance (P_d = 0
    # for a ball row, whose play is in its geometry): the journal's play is the sum.
    play = p[PB_CLEAR_K[k]] + 0.5 * p[PB_ROW + k * ROW_SIZE + R_PD]
    if p[TH_P_B_K[k] + TP_ON] == 1.0:
        dc, dAr, dAa, dSG, approach = thermal_growth(y, TH_Y_B_K[k], p, TH_P_B_K[k])
        clear = play + dc
    else:
        dAr = dAa = dSG = approach = 0.0
        clear = play
    (nx, ny, r, rdot, _, ad, dv, Fn, fn, kr, q, T_run, T_brk, valid, fz_el) = station(
        x, yy, vx, vy, Om, y[B_BD_K[k]], mode[MB_RING_K[k]] == 0, active, da_c, k == ax_at,
        p[PB_R_J], p[PB_R_I_K[k]], clear, p[PB_C_D_K[k]], p[PB_CTF_K[k]],
        p[PB_BREAKAWAY_K[k]], p[PB_PAIR_K[k]] == 1.0, p, PB_ROW + k * ROW_SIZE, dAr, dAa, dSG)
    in_rc = 1.0 if (active and mode[MB_RC_K[k]] == 1 and Fn > 0.0) else 0.0
    return (nx, ny, r, rdot, ad, dv, Fn, fn, kr, q, T_run, T_brk, valid, fz_el, in_rc,
            1.0 if active else 0.0, clear, approach)


assert N_ST == 2  # _station_values lists the stations' calls


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def _station_values(y: np.ndarray, mode: np.ndarray, p: np.ndarray, da_c: float, ax_at: int,
                    Om: float, flex: bool) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """Every station's values, ``sv[k][W_*]``."""
    return (_station_value(0, y, mode, p, da_c, ax_at, Om, flex),
            _station_value(1, y, mode, p, da_c, ax_at, Om, flex))


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def _support(k: int, y: np.ndarray, p: np.ndarray) -> tuple[float, float, float, float]:
    """The force of station k's support on its housing, and the housing's own weight per unit
    mass (gravity's lateral part); zeros where rigidly mounted."""
    if p[PB_SUP_ON_K[k]] != 1.0:
        return 0.0, 0.0, 0.0, 0.0
    fx, fy = support_force(y[B_SX_K[k]], y[B_SY_K[k]], y[B_SVX_K[k]], y[B_SVY_K[k]],
                           p[PB_SUP_K_K[k]], p[PB_SUP_C_K[k]], p[PB_SUP_GAP_K[k]],
                           p[PB_SUP_K3_K[k]])
    return fx, fy, p[PB_GRAV_X], p[PB_GRAV_Y]


# Not inlined: called only in a case with AMBs, so that the paper's drop keeps a lean kernel.
@njit(cache=True, borrowed=True, error_model="numpy")
def _amb_forces(t: float, y: np.ndarray, p: np.ndarray) -> tuple[float, ...]:
    """The AMBs' force on the rotor (F_x, F_y at G, the moments M_x, M_y, the thrust AMB's F_z),
    their power, and the PID integrators' rates (plane 0's x, y, plane 1's x, y), at t
    (model.md Eq. 2.3a)."""
    assert N_AMB_PLANES == 2  # the rates returned
    e = amb_decay(t, p[PB_AMB_T_FAIL], p[PB_AMB_TAU])
    fx = fy = mx = my = power = 0.0
    q0x = q0y = q1x = q1y = 0.0
    for j in range(N_AMB_PLANES):
        if p[PB_AMB_ON_J[j]] != 1.0:
            continue
        a = p[PB_AMB_H_J[j]]
        wx, wy = ab_offset(y[B_X0], y[B_Y0], y[B_PX], y[B_PY], a)
        vx, vy = ab_offset(y[B_VX0], y[B_VY0], y[B_WX], y[B_WY], a)
        gx, gy = amb_plane_force(j, wx, wy, vx, vy, e, y, p)
        if p[PB_AMB_KI_J[j]] != 0.0:
            if j == 0:
                q0x, q0y = wx, wy
            else:
                q1x, q1y = wx, wy
        fx += gx
        fy += gy
        mx -= a * gy
        my += a * gx
        power += gx * vx + gy * vy  # a held centre has no velocity: the tilt's part only
    fz, pz = _thrust_amb(t, y, p)
    return fx, fy, mx, my, fz, power + pz, q0x, q0y, q1x, q1y


@njit(cache=True, borrowed=True, error_model="numpy")
def _thrust_amb(t: float, y: np.ndarray, p: np.ndarray) -> tuple[float, float]:
    """The thrust AMB's force F_z on the rotor and its power (0, 0 without one)."""
    if p[PB_AMB_KZ] > 0.0:
        e = amb_decay(t, p[PB_AMB_T_FAIL], p[PB_AMB_TAU])
        ez = e if p[PB_AMB_FAIL_Z] == 1.0 else 1.0
        fz = amb_force(y[B_Z], y[B_VZ], p[PB_AMB_KZ], p[PB_AMB_CZ], p[PB_AMB_BZ], 0.0, ez)
        return fz, fz * y[B_VZ]
    return 0.0, 0.0


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def _mobility(inv_m: float, Jd: float, h: float, g: float) -> float:
    """The lateral mobility of AB point h to a force at AB point g: 1/m + h g / J_d."""
    return inv_m + h * g / Jd


@njit(cache=True, borrowed=True, error_model="numpy")
def _station_heat(y, p, sv, lam, Te, Fz, Fz_el, Fzr, vz_rel, Om, bd_a, ax_at, dy) -> None:
    """Each station's heat into its thermal network (model.md §12.2): its rub's (cylinder
    friction, its share of the axial friction by normal force, the end face at the station
    that carries it) and its bearing's own (ring torque, contact damping, the end face's axial
    damping), so that the stations' sums are the dissipation paths' rates."""
    i_e = N_ST
    N_ax = 0.0
    for k in range(N_ST):
        N_ax += sv[k][W_FN] if sv[k][W_IN_RC] == 1.0 else 0.0
    P_ax = -Fzr * vz_rel
    for k in range(N_ST):
        slide = -lam[k] * sv[k][W_DV]
        roll = -lam[i_e + 1 + k] * y[B_BD_K[k]] + (sv[k][W_FN] - sv[k][W_FE]) * sv[k][W_RD]
        if N_ax > 0.0:
            slide += P_ax * (sv[k][W_FN] / N_ax if sv[k][W_IN_RC] == 1.0 else 0.0)
        elif k == 0:
            slide += P_ax
        if k == ax_at:
            slide += -Te * (Om - bd_a)
            roll += -(Fz - Fz_el) * vz_rel
        if p[TH_P_B_K[k] + TP_ON] == 1.0:
            thermal_rates(y, TH_Y_B_K[k], p, TH_P_B_K[k], slide, roll, dy)
        else:  # a switched-off station's slot: its states stay as they started
            for i in range(N_TH_STATE):
                dy[TH_Y_B_K[k] + i] = 0.0


@njit(cache=True, borrowed=True, error_model="numpy")
def evaluate_b(
    t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray, o: np.ndarray,
    work: np.ndarray,
) -> None:
    """State derivative ``dy`` and observables ``o`` of model B at (t, y) in ``mode``: the
    rigid rotor's, or (``PB_FLEX``) a flexible rotor's reduced coordinates'. Each is compiled
    on its own (``flex`` a constant in each), so that the rigid rotor's evaluation carries none
    of the flexible one's branches."""
    if p[PB_FLEX] == 1.0:
        _evaluate(t, y, mode, p, dy, o, work, True)
    else:
        _evaluate(t, y, mode, p, dy, o, work, False)


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def _evaluate(
    t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray, o: np.ndarray,
    work: np.ndarray, flex: bool,
) -> None:
    """The stations' sums are formed as sums of their own (then added to the rotor's terms), in
    station order."""
    m = p[PB_MASS]
    Jd = p[PB_JD]
    Jp = p[PB_JP]
    inv_m = 0.0 if p[PB_COM_FIXED] == 1.0 else 1.0 / m
    R_j = p[PB_R_J]
    R_e = p[PB_R_E]
    hyst = p[PB_HYST]
    tau = p[PB_TAU_B]
    ax_at = 1 if p[PB_AXIAL_AT] == 1.0 else 0
    Om = y[B_OM]
    vz = y[B_VZ]
    wx = y[B_WX]
    wy = y[B_WY]
    # The rotor's axial motion relative to the housing whose end face takes the weight (the
    # housing at rest where it is rigid axially).
    inv_mh = p[PB_ASUP_INV_M]
    vz_rel = vz - y[B_SVZ]
    da = -(y[B_Z] - y[B_SZ] + p[PB_GAP_A])
    da_c = da if da > 0.0 else 0.0
    sv = _station_values(y, mode, p, da_c, ax_at, Om, flex)
    Fz_el = sv[0][W_FZ]
    for k in range(1, N_ST):
        Fz_el += sv[k][W_FZ]
    Fz, ka = sopanen_damped_force(Fz_el, da_c, -vz_rel, p[PB_C_D_K[ax_at]])
    in_axial = mode[MB_AC] == 1 and Fz > 0.0
    # The supports' spring and damper forces on their housings (none where rigidly mounted).
    sup = (_support(0, y, p), _support(1, y, p))
    Fh = 0.0
    if p[PB_ASUP_ON] == 1.0:
        # the mount's law along one axis (support_force with no play and no cubic term)
        Fh = support_force(y[B_SZ], 0.0, y[B_SVZ], 0.0, p[PB_ASUP_K], p[PB_ASUP_C], 0.0, 0.0)[0]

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
    h0 = p[PB_H_K[0]]
    sqx = -sv[0][W_FN] * sv[0][W_NX]
    sqy = -sv[0][W_FN] * sv[0][W_NY]
    smx = h0 * sv[0][W_FN] * sv[0][W_NY]
    smy = -h0 * sv[0][W_FN] * sv[0][W_NX]
    for k in range(1, N_ST):
        h = p[PB_H_K[k]]
        sqx -= sv[k][W_FN] * sv[k][W_NX]
        sqy -= sv[k][W_FN] * sv[k][W_NY]
        smx += h * sv[k][W_FN] * sv[k][W_NY]
        smy -= h * sv[k][W_FN] * sv[k][W_NX]
    # Gravity's lateral part acts at the centre of mass (0 for a vertical rotor); a force, so
    # that a centre held by its constraint (inv_m = 0) stays held.
    # The AMBs until (and as) they fail: forces at their planes (0 without AMBs).
    if p[PB_AMB_ON] == 1.0 and not flex:
        Fax, Fay, Max, May, Faz, P_amb, q0x, q0y, q1x, q1y = _amb_forces(t, y, p)
    else:
        Fax = Fay = Max = May = Faz = P_amb = q0x = q0y = q1x = q1y = 0.0
    ax0 = (Fsx + sqx + m * p[PB_GRAV_X] + Fax) * inv_m
    ay0 = (Fsy + sqy + m * p[PB_GRAV_Y] + Fay) * inv_m
    apx = ((Mcx + smx + Max) - Jp * Om * wy) / Jd
    apy = ((Mcy + smy + May) + Jp * Om * wx) / Jd
    if flex:  # the flexible rotor's coordinates' free accelerations (model.md §13)
        flex_forces(y, p, y[B_TH], Om, -sv[0][W_FN] * sv[0][W_NX], -sv[0][W_FN] * sv[0][W_NY],
                    -sv[1][W_FN] * sv[1][W_NX], -sv[1][W_FN] * sv[1][W_NY], work, W_FLEX_F)
        if p[PB_AMB_ON] == 1.0:  # the AMBs at their planes' nodes, the thrust AMB as model B's
            P_amb, q0x, q0y, q1x, q1y = flex_amb_forces(t, y, p, work, W_FLEX_F)
            Faz, P_az = _thrust_amb(t, y, p)
            P_amb += P_az
        flex_accelerate(p, work, W_FLEX_F, W_FLEX_A)

    # The spin's own torques (a coast-down's drag, a drive): its free acceleration, which the
    # cylinder and face slip rates carry (R_j Ω̇ and Ω̇).
    T_drag = spin_drag_torque(Om, p[PB_DRAG_T0], p[PB_DRAG_C1], p[PB_DRAG_C2])
    T_drive = p[PB_DRIVE_T]
    a_spin = (T_drag + T_drive) / Jp

    # ---- stick system over λ = (F_f,k …, T_e, T_r,k …) --------------------------------------------
    n_l = N_LAMBDA
    i_e = N_ST  # the end face's torque; ring torques at N_ST + 1 + k
    w0 = 0  # the stick system's place in work
    A = work[w0 : w0 + n_l * n_l].reshape((n_l, n_l))
    b = work[w0 + n_l * n_l : w0 + n_l * (n_l + 1)]
    lam = work[w0 + n_l * (n_l + 1) : w0 + n_l * (n_l + 2)]
    stuck = work[w0 + n_l * (n_l + 2) : w0 + n_l * (n_l + 3)]
    for i in range(n_l * n_l):
        work[w0 + i] = 0.0
    J_a = p[PB_J_IR_K[ax_at]]
    # A bushing has no ring: its sleeve is the housing's, the ring's terms drop out.
    for k in range(N_ST):
        h = p[PB_H_K[k]]
        R_i = p[PB_R_I_K[k]]
        J_k = p[PB_J_IR_K[k]]
        fr = not fixed_ring(p, PB_ROW + k * ROW_SIZE)
        tx, ty = -sv[k][W_NY], sv[k][W_NX]
        # A supported housing takes the reaction of the friction too (1/m_s along t).
        A[k, k] = ((flex_mobility(p, k, k, tx, ty, tx, ty) if flex else
                    _mobility(inv_m, Jd, h, h)) + R_j * R_j / Jp
                   + (R_i * R_i / J_k if fr else 0.0) + p[PB_SUP_INV_M_K[k]])
        for j in range(k + 1, N_ST):
            if flex:
                A[k, j] = (flex_mobility(p, k, j, tx, ty, -sv[j][W_NY], sv[j][W_NX])
                           + R_j * R_j / Jp)
            else:
                A[k, j] = ((tx * -sv[j][W_NY] + ty * sv[j][W_NX])
                           * _mobility(inv_m, Jd, h, p[PB_H_K[j]]) + R_j * R_j / Jp)
        A[k, i_e] = R_j / Jp + (R_i / J_k if (ax_at == k and fr) else 0.0)
        A[k, i_e + 1 + k] = -R_i / J_k if fr else 0.0
        A[i_e, i_e + 1 + k] = -1.0 / J_k if (ax_at == k and fr) else 0.0
        A[i_e + 1 + k, i_e + 1 + k] = 1.0 / J_k if fr else 1.0  # a bushing's: never stuck
    A[i_e, i_e] = 1.0 / Jp + (0.0 if fixed_ring(p, PB_ROW + ax_at * ROW_SIZE) else 1.0 / J_a)
    for i in range(n_l):
        for j in range(i):
            A[i, j] = A[j, i]
    bd_a = y[B_BD_K[ax_at]]
    face = mode[MB_FACE]
    for k in range(N_ST):
        h = p[PB_H_K[k]]
        tx, ty = -sv[k][W_NY], sv[k][W_NX]
        # Free tangential rate of the AB point: t·a − ṙ α̇ (the turning of t).
        # Relative to the housing, whose free acceleration along t is its support's force's
        # (the normal force is along n).
        if flex:
            akx, aky = work[W_FLEX_A + 2 * k], work[W_FLEX_A + 2 * k + 1]
        else:
            akx, aky = ax0 + h * apy, ay0 - h * apx
        akx -= sup[k][0] * p[PB_SUP_INV_M_K[k]] + sup[k][2]
        aky -= sup[k][1] * p[PB_SUP_INV_M_K[k]] + sup[k][3]
        free = ((akx * tx + aky * ty - sv[k][W_RD] * sv[k][W_AD])
                if sv[k][W_R] > 1e-3 * p[PB_CLEAR_K[k]] else 0.0)
        b[k] = -sv[k][W_DV] / tau - free - R_j * a_spin
        b[i_e + 1 + k] = -y[B_BD_K[k]] / tau
        in_rc = sv[k][W_IN_RC] == 1.0
        cyl = mode[MB_CYL_K[k]]
        ring = mode[MB_RING_K[k]]
        active = sv[k][W_ACTIVE] == 1.0
        stuck[k] = 1.0 if (in_rc and cyl == 0) else 0.0
        fr = not fixed_ring(p, PB_ROW + k * ROW_SIZE)
        stuck[i_e + 1 + k] = 1.0 if (active and ring == 0 and fr) else 0.0
        lam[k] = coulomb_slip_force(p[PB_MU_K[k]], sv[k][W_FN], cyl) if (
            in_rc and cyl != 0) else 0.0
        lam[i_e + 1 + k] = -sv[k][W_TR] * ring if (active and ring != 0 and fr) else 0.0
    b[i_e] = -(Om - bd_a) / tau - a_spin
    stuck[i_e] = 1.0 if (in_axial and face == 0) else 0.0
    lam[i_e] = coulomb_slip_force(p[PB_MU_K[ax_at]], Fz * R_e, face) if (
        in_axial and face != 0) else 0.0
    n_stuck = 0.0
    for i in range(n_l):
        n_stuck += stuck[i]
    if n_stuck > 0.0:
        solve_stick(work, w0, w0 + n_l * n_l, w0 + n_l * (n_l + 1), w0 + n_l * (n_l + 2), n_l)
    Te = lam[i_e]
    for k in range(N_ST):
        o[O_G_CYL_K[k]] = p[PB_MU_S_K[k]] * sv[k][W_FN] * (1.0 + hyst) - abs(lam[k])
        o[O_G_RING_K[k]] = sv[k][W_TB] * (1.0 + hyst) - abs(lam[i_e + 1 + k])
    mu_s_a = p[PB_MU_S_K[ax_at]]
    o[O_G_FACE] = mu_s_a * Fz * R_e * (1.0 + hyst) - abs(Te)

    # ---- axial cylinder friction, both ABs together (model.md §6.3) -------------------------------
    any_rc = False
    N_ax = 0.0
    for k in range(N_ST):
        in_rc = sv[k][W_IN_RC] == 1.0
        any_rc = any_rc or in_rc
        N_ax += sv[k][W_FN] if in_rc else 0.0
    axial_active = any_rc and (p[PB_AXIAL_LITERAL] == 1.0 or mode[MB_AC] == 0)
    # The thrust AMB's force enters the axial stick force as a change of the weight.
    Fzr, o[O_G_AX] = axial_cylinder_friction(axial_active, mode[MB_AX], m, vz_rel,
                                             p[PB_GRAV] - Faz / m if Faz != 0.0 else p[PB_GRAV],
                                             Fz, tau, N_ax, p[PB_MU_K[0]], p[PB_MU_S_K[0]], hyst,
                                             inv_mh, Fh)

    # ---- equations of motion (model.md Eq. 2.3-2.6) ------------------------------------------
    sqx = sqy = smx = smy = s_ff = s_cyl = s_ring = s_damp = s_el = 0.0
    s_sup = 0.0
    for k in range(N_ST):
        h = p[PB_H_K[k]]
        Fn, Ff = sv[k][W_FN], lam[k]
        fx = -Fn * sv[k][W_NX] - Ff * sv[k][W_NY]
        fy = -Fn * sv[k][W_NY] + Ff * sv[k][W_NX]
        # The housing: the contact's reaction and its support's force.
        svx, svy = y[B_SVX_K[k]], y[B_SVY_K[k]]
        inv_ms = p[PB_SUP_INV_M_K[k]]
        dy[B_SX_K[k]] = svx
        dy[B_SY_K[k]] = svy
        dy[B_SVX_K[k]] = (sup[k][0] - fx) * inv_ms + sup[k][2]
        dy[B_SVY_K[k]] = (sup[k][1] - fy) * inv_ms + sup[k][3]
        s_sup += p[PB_SUP_C_K[k]] * (svx * svx + svy * svy)
        # What the support gives the frame: its spring and damper force.
        # (A rigidly mounted station gives the frame its contact force.)
        if p[PB_SUP_ON_K[k]] == 1.0:
            o[O_SUPF_K[k]] = np.sqrt(sup[k][0] * sup[k][0] + sup[k][1] * sup[k][1])
        else:
            o[O_SUPF_K[k]] = np.sqrt(fx * fx + fy * fy)
        Tr = lam[i_e + 1 + k]
        bd = y[B_BD_K[k]]
        rd = sv[k][W_RD]
        if k == 0:
            sqx, sqy, smx, smy = fx, fy, -h * fy, h * fx
            s_ff = Ff
            s_cyl = -Ff * sv[k][W_DV]
            s_ring = -Tr * bd
            s_damp = (Fn - sv[k][W_FE]) * rd
            s_el = sv[k][W_FE] * rd
        else:
            sqx += fx
            sqy += fy
            smx -= h * fy
            smy += h * fx
            s_ff += Ff
            s_cyl -= Ff * sv[k][W_DV]
            s_ring -= Tr * bd
            s_damp += (Fn - sv[k][W_FE]) * rd
            s_el += sv[k][W_FE] * rd
        Te_k = Te if ax_at == k else 0.0
        dy[B_BE_K[k]] = bd
        dy[B_BD_K[k]] = (0.0 if fixed_ring(p, PB_ROW + k * ROW_SIZE) else
                         (-p[PB_R_I_K[k]] * Ff - Te_k + Tr) / p[PB_J_IR_K[k]])
        dy[B_AL_K[k]] = sv[k][W_AD]
    dy[B_X0] = y[B_VX0]
    dy[B_Y0] = y[B_VY0]
    dy[B_PX] = wx
    dy[B_PY] = wy
    dy[B_VX0] = (Fsx + sqx + m * p[PB_GRAV_X] + Fax) * inv_m
    dy[B_VY0] = (Fsy + sqy + m * p[PB_GRAV_Y] + Fay) * inv_m
    dy[B_WX] = ((Mcx + smx + Max) - Jp * Om * wy) / Jd
    dy[B_WY] = ((Mcy + smy + May) + Jp * Om * wx) / Jd
    dy[B_Z] = vz
    dy[B_VZ] = (-m * p[PB_GRAV] + Fz + Fzr + Faz) / m
    dy[B_SZ] = y[B_SVZ]
    dy[B_SVZ] = (Fh - Fz - Fzr) * inv_mh
    s_sup += p[PB_ASUP_C] * y[B_SVZ] * y[B_SVZ]
    dy[B_TH] = Om
    dy[B_OM] = (R_j * s_ff + Te + T_drag + T_drive) / Jp
    dy[B_ECYL] = s_cyl
    dy[B_EAX] = -Fzr * vz_rel
    dy[B_EFACE] = -Te * (Om - bd_a)
    dy[B_ERING] = s_ring
    dy[B_EDAMP] = s_damp - (Fz - Fz_el) * vz_rel
    dy[B_WU] = Fsx * y[B_VX0] + Fsy * y[B_VY0] + Mcx * wx + Mcy * wy
    if flex:  # the lateral motion is the reduced coordinates': the rigid body's stays 0
        for i in range(B_WY + 1):
            dy[i] = 0.0
        dy[B_WU] = flex_equations(y, p, y[B_TH], Om, -lam[0] * sv[0][W_NY], lam[0] * sv[0][W_NX],
                                  -lam[1] * sv[1][W_NY], lam[1] * sv[1][W_NX], work, W_FLEX_A, dy)
    dy[B_WEL] = s_el - Fz_el * vz_rel
    # The supports' dampers dissipate c v²; their springs store energy (the energy balance
    # reads it from the displacements).
    dy[B_ESUP] = s_sup
    dy[B_EDRAG] = -T_drag * Om
    dy[B_WDRIVE] = T_drive * Om
    # A held centre of mass takes the AMBs' translational force in its constraint (no work).
    dy[B_WAMB] = P_amb
    dy[B_QX_J[0]] = q0x
    dy[B_QY_J[0]] = q0y
    dy[B_QX_J[1]] = q1x
    dy[B_QY_J[1]] = q1y
    o[O_ASUPF] = Fh
    if p[TH_P_B_K[0] + TP_ON] == 1.0:
        _station_heat(y, p, sv, lam, Te, Fz, Fz_el, Fzr, vz_rel, Om, bd_a, ax_at, dy)

    # ---- observables: station k in its slots (common.layout's *_K) ----------------------------------
    tc = 0.0
    in_contact = mode[MB_AC] == 1
    in_rc_flag = False
    for k in range(N_ST):
        active = sv[k][W_ACTIVE] == 1.0
        o[O_FN_K[k]] = sv[k][W_FN]
        o[O_FN_EL_K[k]] = sv[k][W_FE]
        o[O_FF_K[k]] = lam[k]
        o[O_TR_K[k]] = lam[i_e + 1 + k]
        o[O_TIE_K[k]] = sv[k][W_TR]
        o[O_DR_K[k]] = max(sv[k][W_R] - sv[k][W_CLEAR], 0.0) if active else 0.0
        o[O_CLEAR_K[k]] = sv[k][W_CLEAR]
        o[O_PRELOAD_K[k]] = sv[k][W_PRE]
        o[O_DV_K[k]] = sv[k][W_DV]
        o[O_R_K[k]] = sv[k][W_R]
        o[O_AD_K[k]] = sv[k][W_AD]
        o[O_QMAX_K[k]] = sv[k][W_Q]
        o[O_KR_K[k]] = sv[k][W_KR]
        o[O_VALID_K[k]] = sv[k][W_VAL]
        rc = active and mode[MB_RC_K[k]] == 1
        in_contact = in_contact or rc
        in_rc_flag = in_rc_flag or rc
    o[O_FZ] = Fz
    o[O_FZR] = Fzr
    o[O_TE] = Te
    o[O_DA] = da_c
    o[O_VE] = face_slip_velocity(R_e, Om, bd_a)
    o[O_KA] = ka
    # Step cap: the smallest mass/stiffness ratio, each AB with its own effective mass 1/μ_kk.
    if in_contact:
        for k in range(N_ST):
            kr = sv[k][W_KR]
            if kr > 0.0:
                h = p[PB_H_K[k]]
                mob = (flex_mobility(p, k, k, sv[k][W_NX], sv[k][W_NY], sv[k][W_NX],
                                     sv[k][W_NY]) if flex else _mobility(inv_m, Jd, h, h))
                t_k = 1.0 / ((mob + p[PB_SUP_INV_M_K[k]]) * kr)
                tc = t_k if tc == 0.0 else min(tc, t_k)
        if ka > 0.0:
            ta = 1.0 / ((1.0 / m + inv_mh) * ka) if inv_mh > 0.0 else m / ka
            tc = ta if tc == 0.0 else min(tc, ta)
    o[O_TCONTACT] = tc
    o[O_IN_CONTACT] = 1.0 if in_contact else 0.0
    o[O_IN_RC] = 1.0 if in_rc_flag else 0.0
