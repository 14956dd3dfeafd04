"""Model B's table: the free 5-DOF rigid rotor with upper and lower auxiliary bearings.

State (model.md §2.1, Eq. 2.3): centre-of-mass translation x0, y0, tilts ψx, ψy and their
rates, axial z, spin θ, one inner-ring angle per AB, one whirl angle per AB, and the energy
accumulators (sums over both bearings). The AB points sit at signed heights h above the centre
of mass (upper +l_u, lower −l_l): x_k = x0 + h_k ψy, y_k = y0 − h_k ψx (model.md Eq. 1.1).

Observables and events share model A's index space (the upper AB in A's slots, the lower AB in
the ``*_lower`` slots), so the integrator, the peak channels and the run files need no branch.
"""

from __future__ import annotations

STATE_FIELDS_B: tuple[tuple[str, str, str], ...] = (
    ("x0", "m", "centre-of-mass position, x"),
    ("y0", "m", "centre-of-mass position, y"),
    ("tilt_x", "rad", "tilt psi_x about x"),
    ("tilt_y", "rad", "tilt psi_y about y"),
    ("vx0", "m s-1", "centre-of-mass velocity, x"),
    ("vy0", "m s-1", "centre-of-mass velocity, y"),
    ("tilt_rate_x", "rad s-1", "tilt rate d(psi_x)/dt"),
    ("tilt_rate_y", "rad s-1", "tilt rate d(psi_y)/dt"),
    ("z", "m", "axial position (up, 0 at levitation)"),
    ("vz", "m s-1", "axial velocity"),
    ("spin_angle", "rad", "rotor spin angle theta"),
    ("spin_speed", "rad s-1", "rotor spin speed Omega"),
    ("inner_ring_angle", "rad", "upper AB inner-ring angle beta"),
    ("inner_ring_speed", "rad s-1", "upper AB inner-ring speed beta_dot"),
    ("inner_ring_angle_lower", "rad", "lower AB inner-ring angle"),
    ("inner_ring_speed_lower", "rad s-1", "lower AB inner-ring speed"),
    ("whirl_angle", "rad", "upper AB: unwrapped whirl (revolution) angle alpha"),
    ("whirl_angle_lower", "rad", "lower AB: unwrapped whirl angle"),
    ("energy_cylinder_friction", "J", "energy dissipated by tangential cylinder friction"),
    ("energy_axial_friction", "J", "energy dissipated by axial cylinder friction"),
    ("energy_face_friction", "J", "energy dissipated by end-face friction"),
    ("energy_ring_friction", "J", "energy dissipated between inner and outer rings"),
    ("energy_damping", "J", "energy dissipated by contact damping"),
    ("work_unbalance", "J", "work done on the rotor by the unbalance"),
    ("work_contact_elastic", "J", "work of the elastic contact forces (energy stored in the ABs)"),
)
N_STATE_B = len(STATE_FIELDS_B)
N_ERR_B = 16  # x0 … inner_ring_speed_lower are error-controlled; the rest are quadratures
(
    B_X0, B_Y0, B_PX, B_PY, B_VX0, B_VY0, B_WX, B_WY, B_Z, B_VZ, B_TH, B_OM, B_BE, B_BD,
    B_BE_L, B_BD_L, B_AL, B_AL_L, B_ECYL, B_EAX, B_EFACE, B_ERING, B_EDAMP, B_WU, B_WEL,
) = range(N_STATE_B)

PARAM_FIELDS_B: tuple[tuple[str, str, str], ...] = (
    ("MASS", "kg", "rotor mass m"),
    ("JD", "kg m2", "transverse inertia J_d about the centre of mass"),
    ("JP", "kg m2", "polar inertia J_p"),
    ("H_U", "m", "signed height of the upper AB above the centre of mass (+l_u)"),
    ("H_L", "m", "signed height of the lower AB (−l_l)"),
    ("LOWER_ON", "1", "1: the lower AB exists"),
    ("COM_FIXED", "1", "1: the centre of mass is held laterally (constraint option)"),
    ("AXIAL_AT", "1", "0: the end-face contact is at the upper AB, 1: at the lower"),
    ("R_J", "m", "journal radius d_R / 2"),
    ("R_I", "m", "upper AB inner-ring bore radius"),
    ("R_I_L", "m", "lower AB inner-ring bore radius"),
    ("R_E", "m", "end-face friction radius R_e"),
    ("CLEAR", "m", "upper AB radial clearance"),
    ("CLEAR_L", "m", "lower AB radial clearance"),
    ("GAP_A", "m", "axial gap g_a"),
    ("E_STATIC", "kg m", "static unbalance m e at the centre of mass"),
    ("COS_STATIC", "1", "cosine of the static unbalance's phase"),
    ("SIN_STATIC", "1", "sine of the static unbalance's phase"),
    ("U_COUPLE", "kg m2", "couple unbalance (J_d − J_p) tau"),
    ("COS_COUPLE", "1", "cosine of the couple unbalance's phase"),
    ("SIN_COUPLE", "1", "sine of the couple unbalance's phase"),
    ("GRAV", "m s-2", "gravity g"),
    ("MU", "1", "upper AB kinetic friction coefficient (also the axial cylinder friction)"),
    ("MU_S", "1", "upper AB static friction coefficient"),
    ("MU_L", "1", "lower AB kinetic friction coefficient"),
    ("MU_S_L", "1", "lower AB static friction coefficient"),
    ("C_D", "s", "upper AB Sopanen damping factor"),
    ("C_D_L", "s", "lower AB Sopanen damping factor"),
    ("CTF", "1", "upper AB friction torque coefficient"),
    ("CTF_L", "1", "lower AB friction torque coefficient"),
    ("J_IR", "kg m2", "upper AB effective inner-ring inertia"),
    ("J_IR_L", "kg m2", "lower AB effective inner-ring inertia"),
    ("BREAKAWAY", "1", "upper AB starting-torque factor"),
    ("BREAKAWAY_L", "1", "lower AB starting-torque factor"),
    ("AXIAL_LITERAL", "1", "1: axial cylinder friction also during end-face contact"),
    ("PAIR", "1", "upper AB: 1 duplex pair, 0 single row"),
    ("PAIR_L", "1", "lower AB: 1 duplex pair, 0 single row"),
    ("HYST", "1", "stick-leaving hysteresis on the friction bound"),
    ("TAU_B", "s", "Baumgarte time of the stick drift correction"),
)
N_PARAM_BASE_B = len(PARAM_FIELDS_B)
(
    PB_MASS, PB_JD, PB_JP, PB_H_U, PB_H_L, PB_LOWER_ON, PB_COM_FIXED, PB_AXIAL_AT, PB_R_J, PB_R_I,
    PB_R_I_L, PB_R_E, PB_CLEAR, PB_CLEAR_L, PB_GAP_A, PB_E_STATIC, PB_COS_STATIC, PB_SIN_STATIC,
    PB_U_COUPLE, PB_COS_COUPLE, PB_SIN_COUPLE, PB_GRAV, PB_MU, PB_MU_S, PB_MU_L, PB_MU_S_L,
    PB_C_D, PB_C_D_L, PB_CTF, PB_CTF_L,
    PB_J_IR, PB_J_IR_L, PB_BREAKAWAY, PB_BREAKAWAY_L, PB_AXIAL_LITERAL, PB_PAIR, PB_PAIR_L,
    PB_HYST, PB_TAU_B,
) = range(N_PARAM_BASE_B)
PB_ROW = N_PARAM_BASE_B  # upper AB bearing row block; the lower one follows it

MODE_FIELDS_B: tuple[tuple[str, str, str], ...] = (
    ("radial_contact", "1", "upper AB radial contact flag"),
    ("radial_contact_lower", "1", "lower AB radial contact flag"),
    ("axial_contact", "1", "end-face contact flag"),
    ("cylinder_mode", "1", "upper AB cylinder friction: -1/+1 slip direction, 0 stick"),
    ("cylinder_mode_lower", "1", "lower AB cylinder friction: -1/+1 slip direction, 0 stick"),
    ("face_mode", "1", "end-face friction: -1/+1 slip direction, 0 stick"),
    ("ring_mode", "1", "upper AB inner-to-outer ring: -1/+1 rotation direction, 0 stick"),
    ("ring_mode_lower", "1", "lower AB inner-to-outer ring: -1/+1, 0 stick"),
    ("axial_mode", "1", "axial cylinder friction (both ABs): -1/+1 slip direction, 0 stick"),
)
N_MODE_B = len(MODE_FIELDS_B)
MB_RC, MB_RC_L, MB_AC, MB_CYL, MB_CYL_L, MB_FACE, MB_RING, MB_RING_L, MB_AX = range(N_MODE_B)

# ---- per station ------------------------------------------------------------------------------
# Station k's entries in the tables above (0: the upper AB, 1: the lower), so that the kernels
# loop over the stations instead of writing each AB's lines out.
N_ST = 2
B_BE_K = (B_BE, B_BE_L)
B_BD_K = (B_BD, B_BD_L)
B_AL_K = (B_AL, B_AL_L)
PB_H_K = (PB_H_U, PB_H_L)
PB_R_I_K = (PB_R_I, PB_R_I_L)
PB_CLEAR_K = (PB_CLEAR, PB_CLEAR_L)
PB_MU_K = (PB_MU, PB_MU_L)
PB_MU_S_K = (PB_MU_S, PB_MU_S_L)
PB_C_D_K = (PB_C_D, PB_C_D_L)
PB_CTF_K = (PB_CTF, PB_CTF_L)
PB_J_IR_K = (PB_J_IR, PB_J_IR_L)
PB_BREAKAWAY_K = (PB_BREAKAWAY, PB_BREAKAWAY_L)
PB_PAIR_K = (PB_PAIR, PB_PAIR_L)
MB_RC_K = (MB_RC, MB_RC_L)
MB_CYL_K = (MB_CYL, MB_CYL_L)
MB_RING_K = (MB_RING, MB_RING_L)
