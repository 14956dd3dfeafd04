"""Config → flat float64 kernel arrays (parameters, initial state, tolerances, solver)."""

from __future__ import annotations

import numpy as np

from ..bearing.layout import ROW_SIZE
from ..config import Config, lower_bearing_values
from ..models import canonical_name
from ..models.common import layout as L
from ..models.rigid_5dof import layout as LB


def pack_parameters(cfg: Config, *, with_bearings: bool = True) -> np.ndarray:
    """The parameter vector of the case's model (model A: the bearing row block at ``P_ROW``).

    ``with_bearings=False`` leaves the bearing row blocks (Hertz and Sjövall constants) at zero:
    enough for the geometry (the contact flags at the start), and much cheaper to build."""
    if cfg.model == "B":
        return pack_parameters_b(cfg, with_bearings=with_bearings)
    r = cfg.rotor
    ab = cfg.auxiliary_bearing
    p = np.zeros(L.N_PARAM_BASE + ROW_SIZE)
    l2 = r.bearing_distance_m**2
    p[L.P_M_E] = r.transverse_inertia_kg_m2 / l2
    p[L.P_GYRO] = r.polar_inertia_kg_m2 / l2
    p[L.P_MASS] = r.mass_kg
    p[L.P_JP] = r.polar_inertia_kg_m2
    p[L.P_R_J] = 0.5 * r.journal_diameter_m
    p[L.P_R_I] = 0.5 * cfg.inner_ring_bore_m
    p[L.P_R_E] = cfg.face_radius_m
    p[L.P_CLEAR] = cfg.geometry.radial_clearance_m
    p[L.P_GAP_A] = cfg.geometry.axial_gap_m
    p[L.P_U] = r.unbalance_kg_m
    p[L.P_U_PHASE] = r.unbalance_phase_rad
    p[L.P_GRAV] = cfg.gravity_m_s2
    p[L.P_MU] = cfg.friction.coefficient
    p[L.P_MU_S] = cfg.friction.mu_s
    p[L.P_C_D] = cfg.damping.coefficient_s
    p[L.P_CTF] = ab.friction_torque_coefficient
    p[L.P_J_IR] = ab.ring_inertia_kg_m2
    p[L.P_BREAKAWAY] = ab.breakaway_torque_factor
    p[L.P_FACE_LATERAL] = 1.0 if cfg.friction.end_face == "lateral" else 0.0
    p[L.P_AXIAL_LITERAL] = 1.0 if cfg.friction.axial == "literal" else 0.0
    p[L.P_PAIR] = 1.0 if ab.arrangement == "duplex_db" else 0.0
    p[L.P_HYST] = cfg.solver.stick_hysteresis
    p[L.P_TAU_B] = cfg.solver.baumgarte_time_s
    if with_bearings:
        p[L.P_ROW : L.P_ROW + ROW_SIZE] = ab.row.kernel_params
    return p


def pack_parameters_b(cfg: Config, *, with_bearings: bool = True) -> np.ndarray:
    """Model B's parameter vector: upper AB row block at ``PB_ROW``, the lower one after it."""
    r = cfg.rotor
    ab = cfg.auxiliary_bearing
    low = lower_bearing_values(cfg)
    lab = low["bearing"]
    p = np.zeros(LB.N_PARAM_BASE_B + 2 * ROW_SIZE)
    p[LB.PB_MASS] = r.mass_kg
    p[LB.PB_JD] = r.transverse_inertia_kg_m2
    p[LB.PB_JP] = r.polar_inertia_kg_m2
    p[LB.PB_H_U] = r.bearing_distance_m
    p[LB.PB_H_L] = -(r.lower_bearing_distance_m or r.bearing_distance_m)
    p[LB.PB_LOWER_ON] = 1.0 if cfg.lower_bearing.enabled else 0.0
    p[LB.PB_COM_FIXED] = 1.0 if r.center_of_mass_fixed else 0.0
    p[LB.PB_AXIAL_AT] = 1.0 if cfg.geometry.axial_bearing == "lower" else 0.0
    p[LB.PB_R_J] = 0.5 * r.journal_diameter_m
    p[LB.PB_R_I] = 0.5 * cfg.inner_ring_bore_m
    p[LB.PB_R_I_L] = 0.5 * r.journal_diameter_m + low["clearance_m"]
    p[LB.PB_R_E] = cfg.face_radius_m
    p[LB.PB_CLEAR] = cfg.geometry.radial_clearance_m
    p[LB.PB_CLEAR_L] = low["clearance_m"]
    p[LB.PB_GAP_A] = cfg.geometry.axial_gap_m
    p[LB.PB_E_STATIC] = r.static_unbalance_kg_m
    p[LB.PB_COS_STATIC] = np.cos(r.static_unbalance_phase_rad)
    p[LB.PB_SIN_STATIC] = np.sin(r.static_unbalance_phase_rad)
    p[LB.PB_U_COUPLE] = r.couple_unbalance
    p[LB.PB_COS_COUPLE] = np.cos(r.couple_phase)
    p[LB.PB_SIN_COUPLE] = np.sin(r.couple_phase)
    p[LB.PB_GRAV] = cfg.gravity_m_s2
    p[LB.PB_MU] = cfg.friction.coefficient
    p[LB.PB_MU_S] = cfg.friction.mu_s
    p[LB.PB_MU_L] = low["mu"]
    p[LB.PB_MU_S_L] = low["mu_s"]
    p[LB.PB_C_D] = cfg.damping.coefficient_s
    p[LB.PB_C_D_L] = low["c_d"]
    p[LB.PB_CTF] = ab.friction_torque_coefficient
    p[LB.PB_CTF_L] = lab.friction_torque_coefficient
    p[LB.PB_J_IR] = ab.ring_inertia_kg_m2
    p[LB.PB_J_IR_L] = lab.ring_inertia_kg_m2
    p[LB.PB_BREAKAWAY] = ab.breakaway_torque_factor
    p[LB.PB_BREAKAWAY_L] = lab.breakaway_torque_factor
    p[LB.PB_AXIAL_LITERAL] = 1.0 if cfg.friction.axial == "literal" else 0.0
    p[LB.PB_PAIR] = 1.0 if ab.arrangement == "duplex_db" else 0.0
    p[LB.PB_PAIR_L] = 1.0 if lab.arrangement == "duplex_db" else 0.0
    p[LB.PB_HYST] = cfg.solver.stick_hysteresis
    p[LB.PB_TAU_B] = cfg.solver.baumgarte_time_s
    if with_bearings:
        p[LB.PB_ROW : LB.PB_ROW + ROW_SIZE] = ab.row.kernel_params
        p[LB.PB_ROW + ROW_SIZE : LB.PB_ROW + 2 * ROW_SIZE] = lab.row.kernel_params
    return p


def state_fields(cfg: Config):
    return LB.STATE_FIELDS_B if cfg.model == "B" else L.STATE_FIELDS


def mode_fields(cfg: Config):
    return LB.MODE_FIELDS_B if cfg.model == "B" else L.MODE_FIELDS


def n_error_states(cfg: Config) -> int:
    return LB.N_ERR_B if cfg.model == "B" else L.N_ERR


def state_index(cfg: Config, name: str) -> int:
    return [f[0] for f in state_fields(cfg)].index(name)


def initial_state(cfg: Config) -> np.ndarray:
    s = cfg.initial_state
    if cfg.model == "B":
        # The initial AB-point offset and velocity given in initial_state are those of the
        # upper AB; model B starts them as a translation of the whole rotor.
        y = np.zeros(LB.N_STATE_B)
        y[LB.B_X0] = s.x_m
        y[LB.B_Y0] = s.y_m
        y[LB.B_VX0] = s.vx_m_s
        y[LB.B_VY0] = s.vy_m_s
        y[LB.B_Z] = s.z_m
        y[LB.B_VZ] = s.vz_m_s
        y[LB.B_TH] = s.spin_angle_rad
        y[LB.B_OM] = s.spin_speed_rad_s
        y[LB.B_BD] = s.inner_ring_speed_rad_s
        y[LB.B_BD_L] = s.inner_ring_speed_rad_s
        y[LB.B_PX] = s.tilt_x_rad
        y[LB.B_PY] = s.tilt_y_rad
        y[LB.B_WX] = s.tilt_rate_x_rad_s
        y[LB.B_WY] = s.tilt_rate_y_rad_s
        return y
    y = np.zeros(L.N_STATE)
    y[L.S_X] = s.x_m
    y[L.S_Y] = s.y_m
    y[L.S_Z] = s.z_m
    y[L.S_VX] = s.vx_m_s
    y[L.S_VY] = s.vy_m_s
    y[L.S_VZ] = s.vz_m_s
    y[L.S_TH] = s.spin_angle_rad
    y[L.S_OM] = s.spin_speed_rad_s
    y[L.S_BD] = s.inner_ring_speed_rad_s
    return y


def initial_contact_problems(cfg: Config) -> list[tuple[str, object, str]]:
    """(key, value, allowed) for an initial state that starts inside an AB (the rotor would be
    launched by an elastic force of its own making); empty when it starts clear, or when
    ``initial_state.allow_initial_contact`` says the user means it. The geometry is the one the
    solver starts from: the contact flags of ``initial_mode``."""
    s = cfg.initial_state
    if s.allow_initial_contact:
        return []
    mode = initial_mode(initial_state(cfg), pack_parameters(cfg, with_bearings=False),
                        s.inner_ring_speed_rad_s, cfg.model)
    flags = dict(zip([name for name, _, _ in mode_fields(cfg)], mode, strict=True))
    hint = "; set initial_state.allow_initial_contact = true to start in contact on purpose"
    out: list[tuple[str, object, str]] = []
    where = {"radial_contact": "the AB", "radial_contact_lower": "the lower AB"}
    for flag, name in where.items():
        if flags.get(flag) == 1:
            c = (cfg.geometry.radial_clearance_m if flag == "radial_contact"
                 else lower_bearing_values(cfg)["clearance_m"])
            value = {"x_m": s.x_m, "y_m": s.y_m}
            if cfg.model == "B":
                value |= {"tilt_x_rad": s.tilt_x_rad, "tilt_y_rad": s.tilt_y_rad}
            out.append(("initial_state", value, f"the rotor starts inside {name}: its AB point "
                        f"lies beyond the radial clearance {c:.6g} m{hint}"))
    if flags.get("axial_contact") == 1:
        out.append(("initial_state.z_m", s.z_m, f"must be >= -axial_gap_m = "
                    f"{-cfg.geometry.axial_gap_m:.6g} m (the end face){hint}"))
    return out


# A long run's samples go to a file as the run goes (memory stays bounded), so the bound is on
# the data a run may produce: 256 GiB of samples is 11 hours at 10 kHz. A plan that needs
# more is refused before anything runs, with the way out (the disk is checked when it starts).
MAX_OUTPUT_BYTES = 256 * 1024**3
# The whirl verdict and T_t read the one-spin-period average of the whirl speed from the output
# samples; fewer than this many samples per averaging window cannot resolve it.
MIN_SAMPLES_PER_WHIRL_FILTER = 10


def n_output_samples(cfg: Config) -> int:
    """Rows of the output arrays: every sample time k/rate up to t_end, and one to spare."""
    return int(np.floor(cfg.stop.t_end_s * cfg.solver.output_rate_hz + 1e-9)) + 2


def output_plan_problems(cfg: Config) -> list[tuple[str, object, str]]:
    """(key, value, allowed) for an output plan the run cannot hold, or one too coarse for the
    metrics it feeds."""
    from .whirl import filter_length_s

    rate = cfg.solver.output_rate_hz
    n_out = n_output_samples(cfg)
    columns = len(state_fields(cfg)) + L.N_OBS + len(mode_fields(cfg)) + L.N_PEAK
    need = n_out * columns * 8
    out: list[tuple[str, object, str]] = []
    if need > MAX_OUTPUT_BYTES:
        out.append(("solver.output_rate_hz", rate, f"with stop.t_end_s = {cfg.stop.t_end_s:g} s "
                    f"the output would hold {need / 1024**3:.1f} GiB of samples (at most "
                    f"{MAX_OUTPUT_BYTES / 1024**3:.0f} GiB); lower the rate or the end time"))
    min_rate = MIN_SAMPLES_PER_WHIRL_FILTER / filter_length_s(cfg)
    if rate < min_rate:
        out.append(("solver.output_rate_hz", rate, f"must be >= {min_rate:.4g} Hz: the whirl "
                    f"verdict averages over {filter_length_s(cfg) * 1e3:.3g} ms (one spin period) "
                    f"and needs {MIN_SAMPLES_PER_WHIRL_FILTER} samples in it"))
    return out


def absolute_tolerances(cfg: Config) -> np.ndarray:
    sv = cfg.solver
    if cfg.model == "B":
        atol = np.ones(LB.N_STATE_B)
        atol[[LB.B_X0, LB.B_Y0, LB.B_Z]] = sv.atol_position_m
        atol[[LB.B_VX0, LB.B_VY0, LB.B_VZ]] = sv.atol_velocity_m_s
        # Tilts: the position tolerance over the AB lever arm.
        lever = cfg.rotor.bearing_distance_m
        atol[[LB.B_PX, LB.B_PY]] = sv.atol_position_m / lever
        atol[[LB.B_WX, LB.B_WY]] = sv.atol_velocity_m_s / lever
        atol[[LB.B_TH, LB.B_BE, LB.B_BE_L]] = sv.atol_angle_rad
        atol[[LB.B_OM, LB.B_BD, LB.B_BD_L]] = sv.atol_speed_rad_s
        return atol
    atol = np.ones(L.N_STATE)
    atol[[L.S_X, L.S_Y, L.S_Z]] = sv.atol_position_m
    atol[[L.S_VX, L.S_VY, L.S_VZ]] = sv.atol_velocity_m_s
    atol[[L.S_TH, L.S_BE]] = sv.atol_angle_rad
    atol[[L.S_OM, L.S_BD]] = sv.atol_speed_rad_s
    return atol


def solver_vector(cfg: Config) -> np.ndarray:
    """The solver's settings and stop rules (``solver.layout.SV_*``)."""
    sv = cfg.solver
    v = np.zeros(L.N_SOLVER)
    v[L.SV_RTOL] = sv.rtol
    v[L.SV_HMAX_FREE] = sv.max_step_free_s
    v[L.SV_HMAX_CONTACT] = sv.max_step_contact_s
    v[L.SV_FRAC] = sv.contact_period_fraction
    v[L.SV_HMIN] = sv.min_step_s
    v[L.SV_MAX_STEPS] = float(sv.max_steps)
    v[L.SV_OUT_DT] = 1.0 / sv.output_rate_hz
    v[L.SV_VSTICK] = sv.stick_velocity_m_s
    v[L.SV_N_ERR] = float(n_error_states(cfg))
    v[L.SV_F_STOP] = np.inf if cfg.stop.max_normal_force_N is None else cfg.stop.max_normal_force_N
    v[L.SV_STOP_INVALID] = 1.0 if cfg.stop.stop_out_of_validity else 0.0
    return v


def initial_mode(y: np.ndarray, p: np.ndarray, inner_ring_speed: float,
                 model: str = "A") -> np.ndarray:
    """Contact flags from geometry; ring stuck if at rest, else rotating its way."""
    if canonical_name(model) == "rigid_5dof":
        return _initial_mode_b(y, p, inner_ring_speed)
    mode = np.zeros(L.N_MODE, dtype=np.int64)
    r = float(np.hypot(y[L.S_X], y[L.S_Y]))
    mode[L.MD_RC] = 1 if r > p[L.P_CLEAR] else 0
    mode[L.MD_AC] = 1 if -(y[L.S_Z] + p[L.P_GAP_A]) > 0 else 0
    mode[L.MD_CYL] = 1
    mode[L.MD_FACE] = 1
    mode[L.MD_AX] = 1
    mode[L.MD_RING] = 0 if inner_ring_speed == 0.0 else int(np.sign(inner_ring_speed))
    return mode


def _initial_mode_b(y: np.ndarray, p: np.ndarray, inner_ring_speed: float) -> np.ndarray:
    from ..models.rigid_5dof.rhs import ab_point

    mode = np.zeros(LB.N_MODE_B, dtype=np.int64)
    xu, yu, _, _ = ab_point(y, p[LB.PB_H_U])
    xl, yl, _, _ = ab_point(y, p[LB.PB_H_L])
    mode[LB.MB_RC] = 1 if np.hypot(xu, yu) > p[LB.PB_CLEAR] else 0
    if p[LB.PB_LOWER_ON] == 1.0:
        mode[LB.MB_RC_L] = 1 if np.hypot(xl, yl) > p[LB.PB_CLEAR_L] else 0
    mode[LB.MB_AC] = 1 if -(y[LB.B_Z] + p[LB.PB_GAP_A]) > 0 else 0
    for k in (LB.MB_CYL, LB.MB_CYL_L, LB.MB_FACE, LB.MB_AX):
        mode[k] = 1
    ring = 0 if inner_ring_speed == 0.0 else int(np.sign(inner_ring_speed))
    mode[LB.MB_RING] = ring
    mode[LB.MB_RING_L] = ring
    return mode


def python_rhs(p: np.ndarray, mode: np.ndarray):
    """``f(t, y)`` wrapping the compiled right-hand side in a fixed mode, for SciPy's solvers.

    Used to cross-check the compiled integrator against ``scipy.integrate.solve_ivp`` and to
    measure the cost of a Python-driven integration.
    """
    from ..models.rigid_3dof.rhs import evaluate

    o = np.zeros(L.N_OBS)
    work = np.zeros(L.N_WORK)

    def f(t: float, y: np.ndarray) -> np.ndarray:
        dy = np.empty_like(y)
        evaluate(t, y, mode, p, dy, o, work)
        return dy

    return f
