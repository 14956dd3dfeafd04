"""Model B's packer: a Config into its parameter vector (the upper AB's bearing row block at
``PB_ROW``, the lower one after it), initial state, initial mode and absolute tolerances."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...bearing.layout import R_PD, ROW_SIZE
from ...config import has_supports, stations
from ..common import layout as L
from . import layout as LB

if TYPE_CHECKING:
    from ...config import Config

STATE_FIELDS = LB.STATE_FIELDS_B
MODE_FIELDS = LB.MODE_FIELDS_B
N_ERR = LB.N_ERR_B
SPIN_STATE = LB.SPIN_STATE
# solver.frame = "auto" turns this model's steps with the spin where gravity is along it: its
# wiring names the lateral pairs that carry its whirl.
SPIN_FRAME = True


def state_fields(cfg: Config) -> tuple[tuple[str, str, str], ...]:
    """The case's state: model B's, and both station slots' thermal networks where it has
    them."""
    from ...config import has_thermal

    return STATE_FIELDS + (L.thermal_state_fields(LB.N_ST) if has_thermal(cfg) else ())


def n_error_states(cfg: Config) -> int:
    """The supports' states are error-controlled in a case that has a support, the AMB
    integrators (after them) in a case with AMBs; without they stay 0 and out of the norm, so
    that the paper's drop is what it always was."""
    if cfg.machine.amb is not None:
        return LB.N_ERR_AMB_B
    return LB.N_ERR_SUPPORTED_B if has_supports(cfg) else LB.N_ERR_B


def parameters(cfg: Config, *, with_bearings: bool = True) -> np.ndarray:
    """Model B's parameter vector: station k's bearing row block at ``PB_ROW + k ROW_SIZE``.

    A lower AB switched off keeps its slots, filled with the upper AB's values (inactive)."""
    m = cfg.machine
    r = m.rotor
    sts = stations(cfg)
    p = np.zeros(LB.N_PARAM_BASE_B + LB.N_ST * (ROW_SIZE + L.N_TH_PARAM))
    p[LB.PB_MASS] = r.mass_kg
    p[LB.PB_JD] = r.transverse_inertia_kg_m2
    p[LB.PB_JP] = r.polar_inertia_kg_m2
    p[LB.PB_LOWER_ON] = 1.0 if len(sts) == 2 else 0.0
    p[LB.PB_COM_FIXED] = 1.0 if r.center_of_mass_fixed else 0.0
    p[LB.PB_AXIAL_AT] = float(m.axial_station)
    p[LB.PB_R_J] = 0.5 * r.journal_diameter_m
    p[LB.PB_R_E] = m.face_radius_m
    p[LB.PB_GAP_A] = m.axial.gap_m
    p[LB.PB_E_STATIC] = r.static_unbalance_kg_m
    p[LB.PB_COS_STATIC] = np.cos(r.static_unbalance_phase_rad)
    p[LB.PB_SIN_STATIC] = np.sin(r.static_unbalance_phase_rad)
    p[LB.PB_U_COUPLE] = m.couple_unbalance
    p[LB.PB_COS_COUPLE] = np.cos(r.couple_phase)
    p[LB.PB_SIN_COUPLE] = np.sin(r.couple_phase)
    g = m.gravity_vector_m_s2
    p[LB.PB_GRAV] = -g[2]  # along −z: g itself for the paper's vertical rotor
    p[LB.PB_GRAV_X] = g[0]
    p[LB.PB_GRAV_Y] = g[1]
    p[LB.PB_AXIAL_LITERAL] = 1.0 if m.axial.cylinder_friction == "literal" else 0.0
    p[LB.PB_DRAG_T0] = m.drag.constant_N_m
    p[LB.PB_DRAG_C1] = m.drag.linear_N_m_s
    p[LB.PB_DRAG_C2] = m.drag.quadratic_N_m_s2
    p[LB.PB_DRIVE_T] = m.drive.torque_N_m
    if m.amb is not None:
        _pack_amb(cfg, p)
    p[LB.PB_HYST] = cfg.solver.stick_hysteresis
    p[LB.PB_TAU_B] = cfg.solver.baumgarte_time_s
    for k in range(LB.N_ST):
        st = sts[min(k, len(sts) - 1)]
        ab = st.bearing
        # The bore radius d_i/2: the first station's as (d_R + 2c)/2, a later one's as
        # d_R/2 + c (the two round differently; kept so that results stay bit-identical).
        p[LB.PB_R_I_K[k]] = (0.5 * (r.journal_diameter_m + 2.0 * st.clearance_m) if k == 0
                             else 0.5 * r.journal_diameter_m + st.clearance_m)
        # A station switched off sits mirrored below (its slot is inactive).
        p[LB.PB_H_K[k]] = st.height_m if k < len(sts) else -sts[0].height_m
        p[LB.PB_CLEAR_K[k]] = st.clearance_m
        p[LB.PB_MU_K[k]] = st.mu
        p[LB.PB_MU_S_K[k]] = st.mu_s
        p[LB.PB_C_D_K[k]] = st.c_d
        p[LB.PB_CTF_K[k]] = ab.ctf
        p[LB.PB_J_IR_K[k]] = ab.ring_inertia
        p[LB.PB_BREAKAWAY_K[k]] = ab.breakaway_torque_factor
        p[LB.PB_PAIR_K[k]] = 1.0 if ab.arrangement == "duplex_db" else 0.0
        sup = st.support if k < len(sts) else None
        if sup is not None:
            p[LB.PB_SUP_ON_K[k]] = 1.0
            p[LB.PB_SUP_INV_M_K[k]] = 1.0 / sup.mass_kg
            p[LB.PB_SUP_K_K[k]] = sup.radial_stiffness_N_per_m
            p[LB.PB_SUP_C_K[k]] = sup.radial_damping_N_s_per_m
            p[LB.PB_SUP_GAP_K[k]] = sup.radial_gap_m
            p[LB.PB_SUP_K3_K[k]] = sup.cubic_stiffness_N_per_m3
            if sup.axial_stiffness_N_per_m is not None:  # the weight-carrying station (config)
                p[LB.PB_ASUP_ON] = 1.0
                p[LB.PB_ASUP_INV_M] = 1.0 / sup.mass_kg
                p[LB.PB_ASUP_K] = sup.axial_stiffness_N_per_m
                p[LB.PB_ASUP_C] = sup.axial_damping_N_s_per_m
        if with_bearings:
            row = LB.PB_ROW + k * ROW_SIZE
            p[row : row + ROW_SIZE] = ab.kernel_params
    if sts[0].thermal is not None:  # every station has a network (a switched-off slot none)
        from ... import thermal

        for k, net in enumerate(thermal.networks(cfg)):
            p[LB.TH_P_B_K[k] : LB.TH_P_B_K[k] + L.N_TH_PARAM] = net.kernel_block()
    return p


def _pack_amb(cfg: Config, p: np.ndarray) -> None:
    """The AMBs' parameters: planes, static forces, what fails and when (machine.amb)."""
    from .amb import static_forces

    amb = cfg.machine.amb
    p[LB.PB_AMB_ON] = 1.0
    p[LB.PB_AMB_T_FAIL] = amb.failure_time_s
    p[LB.PB_AMB_TAU] = amb.decay_time_s
    if amb.axial_stiffness_N_per_m is not None:
        p[LB.PB_AMB_KZ] = amb.axial_stiffness_N_per_m
        p[LB.PB_AMB_CZ] = amb.axial_damping_N_s_per_m
        p[LB.PB_AMB_BZ] = cfg.machine.rotor.mass_kg * p[LB.PB_GRAV]  # it carries the weight
        p[LB.PB_AMB_FAIL_Z] = 1.0 if amb.failure == "all" else 0.0
    for j, (plane, (bx, by)) in enumerate(zip(amb.planes, static_forces(cfg), strict=True)):
        p[LB.PB_AMB_ON_J[j]] = 1.0
        p[LB.PB_AMB_H_J[j]] = plane.height_m
        p[LB.PB_AMB_K_J[j]] = plane.stiffness_N_per_m
        p[LB.PB_AMB_C_J[j]] = plane.damping_N_s_per_m
        p[LB.PB_AMB_BX_J[j]] = bx
        p[LB.PB_AMB_BY_J[j]] = by
        p[LB.PB_AMB_KPM_J[j]] = plane.residual_stiffness_N_per_m
        p[LB.PB_AMB_KI_J[j]] = plane.integral_gain_N_per_m_s
        fails = amb.failure == "all" or (amb.failure == "plane" and plane.name == amb.failed_plane)
        axis = amb.failed_axis if amb.failure == "axis" else None
        p[LB.PB_AMB_FAIL_X_J[j]] = 1.0 if fails or axis == "x" else 0.0
        p[LB.PB_AMB_FAIL_Y_J[j]] = 1.0 if fails or axis == "y" else 0.0


def _housings_at_rest(cfg: Config, y: np.ndarray) -> None:
    """Each supported housing where it rests under its own weight: gravity's lateral part takes
    it across its play and compresses its spring (a vertical machine's stay at 0)."""
    from ..common.physics import support_rest_deflection

    gx, gy, _ = cfg.machine.gravity_vector_m_s2
    g = float(np.hypot(gx, gy))
    if g == 0.0:
        return
    for st in stations(cfg):
        s = st.support
        if s is None:
            continue
        d = s.radial_gap_m + support_rest_deflection(s.radial_stiffness_N_per_m,
                                                     s.cubic_stiffness_N_per_m3, s.mass_kg * g)
        y[LB.B_SX_K[st.index]] = d * gx / g
        y[LB.B_SY_K[st.index]] = d * gy / g


def initial_state(cfg: Config) -> np.ndarray:
    """Model B's initial state from ``initial_state``."""
    s = cfg.initial_state
    # The initial AB-point offset and velocity given in initial_state are those of the
    # upper AB; model B starts them as a translation of the whole rotor.
    y = np.zeros(len(state_fields(cfg)))
    th = cfg.machine.stations[0].thermal
    if th is not None:  # everything at ambient at the drop (a switched-off slot too)
        for k, st in enumerate(stations(cfg) * LB.N_ST):
            if k < LB.N_ST:
                t0 = LB.TH_Y_B_K[k] + L.TH_T0
                y[t0 : t0 + len(L.THERMAL_NODES)] = (st.thermal or th).ambient_temperature_K
    y[LB.B_X0] = s.x_m
    y[LB.B_Y0] = s.y_m
    y[LB.B_VX0] = s.vx_m_s
    y[LB.B_VY0] = s.vy_m_s
    y[LB.B_Z] = s.z_m
    y[LB.B_VZ] = s.vz_m_s
    y[LB.B_TH] = s.spin_angle_rad
    y[LB.B_OM] = s.spin_speed_rad_s
    sts = stations(cfg)
    for k in range(LB.N_ST):
        # a bushing has no ring: its slot stays at rest (model.md §15)
        kind = sts[min(k, len(sts) - 1)].bearing.kind
        y[LB.B_BD_K[k]] = 0.0 if kind == "bushing" else s.inner_ring_speed_rad_s
    y[LB.B_PX] = s.tilt_x_rad
    y[LB.B_PY] = s.tilt_y_rad
    y[LB.B_WX] = s.tilt_rate_x_rad_s
    y[LB.B_WY] = s.tilt_rate_y_rad_s
    _housings_at_rest(cfg, y)
    amb = cfg.machine.amb
    if amb is not None and amb.levitated_start:
        from .amb import levitated_state

        lev = levitated_state(cfg)
        for name, i in (("x0", LB.B_X0), ("y0", LB.B_Y0), ("vx0", LB.B_VX0), ("vy0", LB.B_VY0),
                        ("tilt_x", LB.B_PX), ("tilt_y", LB.B_PY), ("tilt_rate_x", LB.B_WX),
                        ("tilt_rate_y", LB.B_WY)):
            y[i] = lev[name]
        for j in range(len(amb.planes)):
            if f"integral_x_{j}" in lev:
                y[LB.B_QX_J[j]] = lev[f"integral_x_{j}"]
                y[LB.B_QY_J[j]] = lev[f"integral_y_{j}"]
    elif amb is not None:  # a start off the orbit: the integrators already carry the weight
        from .amb import static_forces

        for j, (plane, (bx, by)) in enumerate(zip(amb.planes, static_forces(cfg), strict=True)):
            ki = plane.integral_gain_N_per_m_s
            if ki > 0.0:
                y[LB.B_QX_J[j]], y[LB.B_QY_J[j]] = -bx / ki, -by / ki
    return y


def absolute_tolerances(cfg: Config) -> np.ndarray:
    """Model B's absolute tolerances per state (the quadratures at 1: they are not controlled)."""
    sv = cfg.solver
    atol = np.ones(len(state_fields(cfg)))
    atol[[LB.B_X0, LB.B_Y0, LB.B_Z]] = sv.atol_position_m
    atol[[LB.B_VX0, LB.B_VY0, LB.B_VZ]] = sv.atol_velocity_m_s
    # Tilts: the position tolerance over the AB lever arm.
    lever = cfg.machine.stations[0].height_m
    atol[[LB.B_PX, LB.B_PY]] = sv.atol_position_m / lever
    atol[[LB.B_WX, LB.B_WY]] = sv.atol_velocity_m_s / lever
    atol[[LB.B_TH, *LB.B_BE_K]] = sv.atol_angle_rad
    atol[[LB.B_OM, *LB.B_BD_K]] = sv.atol_speed_rad_s
    atol[[*LB.B_SX_K, *LB.B_SY_K, LB.B_SZ]] = sv.atol_position_m
    atol[[*LB.B_SVX_K, *LB.B_SVY_K, LB.B_SVZ]] = sv.atol_velocity_m_s
    atol[[*LB.B_QX_J, *LB.B_QY_J]] = sv.atol_position_m * 1.0  # m s: a position over 1 s
    return atol


def initial_mode(y: np.ndarray, p: np.ndarray, inner_ring_speed: float) -> np.ndarray:
    """Contact flags from the geometry at each AB point; rings stuck if at rest."""
    from .rhs import ab_point

    mode = np.zeros(LB.N_MODE_B, dtype=np.int64)
    ring = 0 if inner_ring_speed == 0.0 else int(np.sign(inner_ring_speed))
    for k in range(LB.N_ST):
        x, yy, _, _ = ab_point(y, p[LB.PB_H_K[k]])
        x, yy = x - y[LB.B_SX_K[k]], yy - y[LB.B_SY_K[k]]
        if k == 0 or p[LB.PB_LOWER_ON] == 1.0:
            play = p[LB.PB_CLEAR_K[k]] + 0.5 * p[LB.PB_ROW + k * ROW_SIZE + R_PD]  # kernel's
            mode[LB.MB_RC_K[k]] = 1 if np.hypot(x, yy) > play else 0
        mode[LB.MB_CYL_K[k]] = 1
        mode[LB.MB_RING_K[k]] = ring
    mode[LB.MB_AC] = 1 if -(y[LB.B_Z] - y[LB.B_SZ] + p[LB.PB_GAP_A]) > 0 else 0
    for k in (LB.MB_FACE, LB.MB_AX):
        mode[k] = 1
    return mode
