"""Model A's packer: a Config into its parameter vector, initial state, initial mode and
absolute tolerances (the tables are :mod:`rotordrop.models.common.layout`)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...bearing.layout import ROW_SIZE
from ..common import layout as L

if TYPE_CHECKING:
    from ...config import Config

STATE_FIELDS = L.STATE_FIELDS
MODE_FIELDS = L.MODE_FIELDS
N_ERR = L.N_ERR
SPIN_STATE = L.S_OM  # the state a coast-down's stop watches
# solver.frame = "auto" turns this model's steps with the spin where gravity is along it: its
# wiring names the lateral pairs that carry its whirl.
SPIN_FRAME = True


def state_fields(cfg: Config) -> tuple[tuple[str, str, str], ...]:
    """The case's state: model A's, and its station's thermal network where it has one."""
    from ...config import has_thermal

    return STATE_FIELDS + (L.thermal_state_fields(1) if has_thermal(cfg) else ())


def parameters(cfg: Config, *, with_bearings: bool = True) -> np.ndarray:
    """Model A's parameter vector (the bearing row block at ``P_ROW``).

    ``with_bearings=False`` leaves the bearing row blocks (Hertz and Sjövall constants) at zero:
    enough for the geometry (the contact flags at the start), and much cheaper to build."""
    m = cfg.machine
    r = m.rotor
    st = m.stations[0]
    ab = st.bearing
    p = np.zeros(L.N_PARAM_BASE + ROW_SIZE + L.N_TH_PARAM)
    l2 = st.height_m**2
    p[L.P_M_E] = r.transverse_inertia_kg_m2 / l2
    p[L.P_GYRO] = r.polar_inertia_kg_m2 / l2
    p[L.P_MASS] = r.mass_kg
    p[L.P_JP] = r.polar_inertia_kg_m2
    p[L.P_R_J] = 0.5 * r.journal_diameter_m
    p[L.P_R_I] = 0.5 * (r.journal_diameter_m + 2.0 * st.radial_clearance_m)  # d_i/2
    p[L.P_R_E] = m.face_radius_m
    p[L.P_CLEAR] = st.radial_clearance_m
    p[L.P_GAP_A] = m.axial.gap_m
    p[L.P_U] = r.unbalance_kg_m
    p[L.P_U_PHASE] = r.unbalance_phase_rad
    p[L.P_GRAV] = m.gravity_m_s2
    p[L.P_MU] = st.friction_coefficient
    p[L.P_MU_S] = st.mu_s
    p[L.P_C_D] = st.damping_coefficient_s
    p[L.P_CTF] = ab.ctf
    p[L.P_J_IR] = ab.ring_inertia
    p[L.P_BREAKAWAY] = ab.breakaway_torque_factor
    p[L.P_FACE_LATERAL] = 1.0 if m.axial.end_face_friction == "lateral" else 0.0
    p[L.P_AXIAL_LITERAL] = 1.0 if m.axial.cylinder_friction == "literal" else 0.0
    p[L.P_PAIR] = 1.0 if ab.arrangement == "duplex_db" else 0.0
    p[L.P_HYST] = cfg.solver.stick_hysteresis
    p[L.P_TAU_B] = cfg.solver.baumgarte_time_s
    if with_bearings:
        p[L.P_ROW : L.P_ROW + ROW_SIZE] = ab.kernel_params
    if st.thermal is not None:
        from ... import thermal

        p[L.TH_P_A : L.TH_P_A + L.N_TH_PARAM] = thermal.networks(cfg)[0].kernel_block()
    return p


def initial_state(cfg: Config) -> np.ndarray:
    s = cfg.initial_state
    y = np.zeros(len(state_fields(cfg)))
    if cfg.machine.stations[0].thermal is not None:  # everything at ambient at the drop
        y[L.TH_Y_A + L.TH_T0 : L.TH_Y_A + L.TH_T0 + len(L.THERMAL_NODES)] = (
            cfg.machine.stations[0].thermal.ambient_temperature_K)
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


def absolute_tolerances(cfg: Config) -> np.ndarray:
    sv = cfg.solver
    atol = np.ones(len(state_fields(cfg)))
    atol[[L.S_X, L.S_Y, L.S_Z]] = sv.atol_position_m
    atol[[L.S_VX, L.S_VY, L.S_VZ]] = sv.atol_velocity_m_s
    atol[[L.S_TH, L.S_BE]] = sv.atol_angle_rad
    atol[[L.S_OM, L.S_BD]] = sv.atol_speed_rad_s
    return atol


def initial_mode(y: np.ndarray, p: np.ndarray, inner_ring_speed: float) -> np.ndarray:
    """Contact flags from geometry; ring stuck if at rest, else rotating its way."""
    mode = np.zeros(L.N_MODE, dtype=np.int64)
    r = float(np.hypot(y[L.S_X], y[L.S_Y]))
    mode[L.MD_RC] = 1 if r > p[L.P_CLEAR] else 0
    mode[L.MD_AC] = 1 if -(y[L.S_Z] + p[L.P_GAP_A]) > 0 else 0
    mode[L.MD_CYL] = 1
    mode[L.MD_FACE] = 1
    mode[L.MD_AX] = 1
    mode[L.MD_RING] = 0 if inner_ring_speed == 0.0 else int(np.sign(inner_ring_speed))
    return mode
