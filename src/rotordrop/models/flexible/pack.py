"""Model flexible's packer: the case's finite-element rotor reduced (``rotordrop.fe``), model
B's arrays of its rigid equivalent (the same mass, inertias and stations), and the reduced
coordinates' block appended to the state and the parameters (model.md §13)."""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

import numpy as np

from ...bearing.layout import R_PD, ROW_SIZE
from ..common import layout as L
from ..rigid_5dof import layout as LB
from ..rigid_5dof import pack as PB

if TYPE_CHECKING:
    from ...config import Config
    from ...fe import FERotor, ReducedRotor

MODE_FIELDS = LB.MODE_FIELDS_B
N_ERR = LB.N_ERR_B
SPIN_STATE = LB.SPIN_STATE
# solver.frame = "auto" keeps this model inertial: its lateral motion is in the reduced
# coordinates (the rigid pairs its wiring turns stay zero), which the frame does not turn.
SPIN_FRAME = False
STATE_FIELDS = LB.STATE_FIELDS_B  # the fixed part; the reduced coordinates follow
NODE_TOLERANCE_M = 1e-6  # a station's height must meet a node's within this
# The rigid body's lateral states, which stay 0 in this model (not written to run files).
RIGID_LATERAL = tuple(name for name, _, _ in LB.STATE_FIELDS_B[: LB.B_WY + 1])


def fe_rotor(source: str) -> FERotor:
    """The case's finite elements; a source that cannot be read is the case's error, named."""
    from ... import fe

    try:
        return fe.load(source)
    except (OSError, ImportError, AttributeError, ValueError) as exc:
        from ...casefile import ConfigError

        why = getattr(exc, "strerror", None) or str(exc)
        raise ConfigError([("machine.rotor.finite_elements", source,
                            f"an .npz file (relative to the working directory) or "
                            f"'module:function' that can be loaded ({exc.__class__.__name__}: "
                            f"{why})")]) from None


def _node_at(z: np.ndarray, height_m: float, key: str) -> int:
    """The node at ``height_m`` above the centre of mass (z: the nodes' heights), or a
    ConfigError naming ``key`` and the heights allowed."""
    k = int(np.argmin(np.abs(z - height_m)))
    if abs(z[k] - height_m) > NODE_TOLERANCE_M:
        from ...casefile import ConfigError

        heights = ", ".join(f"{0.0 if abs(v) < 1e-12 else v:.6g}" for v in z)
        raise ConfigError([(key, height_m, "no node there (allowed: a node's height above the "
                            f"centre of mass, {heights} m)")])
    return k


def _heights(cfg: Config) -> np.ndarray:
    rot = fe_rotor(cfg.machine.rotor.finite_elements)
    return rot.nodes_m - rot.center_of_mass_m


def station_nodes(cfg: Config) -> tuple[int, ...]:
    """The nodes the stations sit at: where a node's height above the centre of mass is the
    station's ``height_m``."""
    z = _heights(cfg)
    return tuple(_node_at(z, st.height_m, f"machine.stations.{st.name}.height_m")
                 for st in cfg.machine.stations)


def amb_nodes(cfg: Config) -> tuple[int, ...]:
    """The nodes the AMB planes act at (none without AMBs)."""
    amb = cfg.machine.amb
    if amb is None:
        return ()
    z = _heights(cfg)
    nodes = tuple(_node_at(z, pl.height_m, f"machine.amb.planes.{pl.name}.height_m")
                  for pl in amb.planes)
    if len(set(nodes)) != len(nodes):
        from ...casefile import ConfigError

        pl = amb.planes[-1]
        raise ConfigError([(f"machine.amb.planes.{pl.name}.height_m", pl.height_m,
                            f"a node of its own (node {nodes[-1]} is the other plane's)")])
    return nodes


@functools.lru_cache(maxsize=8)
def _reduced(source: str, nodes: tuple[int, ...], n_modes: int) -> ReducedRotor:
    from ... import fe

    return fe.craig_bampton(fe_rotor(source), nodes, n_modes)


def reduced(cfg: Config) -> ReducedRotor:
    r = cfg.machine.rotor
    return _reduced(r.finite_elements, station_nodes(cfg), r.n_modes)


def rigid_equivalent(cfg: Config) -> Config:
    """Model B's case of the same rigid body (mass, inertias about the centre of mass, the
    stations, the axial contact), without unbalance: its arrays carry what model flexible
    shares with model B."""
    from ...config import Config as Cfg

    rot = fe_rotor(cfg.machine.rotor.finite_elements)
    data = cfg.model_dump(mode="python")
    m = data["machine"]
    m["model"] = "rigid_5dof"
    m["rotor"] = {"mass_kg": rot.mass_kg, "polar_inertia_kg_m2": rot.polar_inertia_kg_m2,
                  "transverse_inertia_kg_m2": rot.transverse_inertia_kg_m2,
                  "journal_diameter_m": cfg.machine.rotor.journal_diameter_m,
                  "unbalance_kg_m": 0.0, "couple_unbalance_kg_m2": 0.0}
    data["analysis"]["shaft_nodes"] = ()  # a rigid body has none
    return Cfg.model_validate(data)


def modal_fields(cfg: Config) -> tuple[tuple[str, str, str], ...]:
    """The reduced coordinates' states: the stations' x, y (named as every model's journal
    points), the fixed-interface modes' amplitudes, their rates, the shaft's damping energy."""
    n_modes = cfg.machine.rotor.n_modes
    pos = (("x", "m", "journal point at the station, x"), ("y", "m", "journal point, y"),
           (L.station_slot("x", 1), "m", "station 1: journal point, x"),
           (L.station_slot("y", 1), "m", "station 1: journal point, y"),
           *((f"modal_amplitude_{j}", "kg0.5 m", f"fixed-interface mode {j}'s amplitude")
             for j in range(n_modes)))
    rate = (("vx", "m s-1", "journal point's velocity at the station, x"),
            ("vy", "m s-1", "journal point's velocity, y"),
            (L.station_slot("vx", 1), "m s-1", "station 1: journal point's velocity, x"),
            (L.station_slot("vy", 1), "m s-1", "station 1: journal point's velocity, y"),
            *((f"modal_rate_{j}", "kg0.5 m s-1", f"fixed-interface mode {j}'s rate")
              for j in range(n_modes)))
    return (*pos, *rate, ("energy_shaft_damping", "J", "energy dissipated by the shaft's own "
                          "damping"))


def state_fields(cfg: Config) -> tuple[tuple[str, str, str], ...]:
    return PB.state_fields(rigid_equivalent(cfg)) + modal_fields(cfg)


def n_error_states(cfg: Config) -> int:
    return PB.n_error_states(rigid_equivalent(cfg))


def error_tail(cfg: Config) -> tuple[int, int]:
    """The reduced coordinates and their rates: error-controlled, after the quadratures."""
    i0 = len(PB.state_fields(rigid_equivalent(cfg)))
    n = reduced(cfg).n
    return i0, i0 + 2 * n


def parameters(cfg: Config, *, with_bearings: bool = True) -> np.ndarray:
    red = reduced(cfg)
    n = red.n
    if n > LB.MAX_FLEX_N:
        from ...casefile import ConfigError

        raise ConfigError([("machine.rotor.n_modes", cfg.machine.rotor.n_modes,
                            f"at most {LB.MAX_FLEX_N - 4} (the kernels' scratch space)")])
    n_nodes = fe_rotor(cfg.machine.rotor.finite_elements).n_nodes
    bad = [k for k in cfg.analysis.shaft_nodes if not 0 <= k < n_nodes]
    if bad:
        from ...casefile import ConfigError

        raise ConfigError([("analysis.shaft_nodes", list(cfg.analysis.shaft_nodes),
                            f"nodes of the rotor, 0 … {n_nodes - 1}")])
    base = PB.parameters(rigid_equivalent(cfg), with_bearings=with_bearings)
    C = damping_matrix(cfg)
    uc, us = unbalance_vectors(cfg)
    gv = gravity_force(cfg)
    t_amb = np.zeros((2 * LB.N_AMB_PLANES, n))  # each plane's node's x and y rows of T
    for j, node in enumerate(amb_nodes(cfg)):
        t_amb[2 * j : 2 * j + 2] = red.node_displacement(node)
    block = np.concatenate([np.linalg.inv(red.M).ravel(), red.K.ravel(), C.ravel(),
                            red.G.ravel(), uc, us, gv, t_amb.ravel()])
    p = np.concatenate([base, block])
    p[LB.PB_FLEX] = 1.0
    p[LB.PB_FLEX_N] = float(n)
    p[LB.PB_FLEX_Y] = float(error_tail(cfg)[0])
    p[LB.PB_FLEX_P] = float(base.size)
    return p


def damping_matrix(cfg: Config) -> np.ndarray:
    """C_r: the shaft's own damping from its matrices, plus the stiffness-proportional part of
    ``shaft_damping_ratio`` (ζ at the first fixed-interface mode, ω ζ/ω₁ at the others)."""
    red = reduced(cfg)
    zeta = cfg.machine.rotor.shaft_damping_ratio
    if zeta > 0.0 and red.fixed_interface_hz.size:
        return red.C + (2.0 * zeta / (2.0 * np.pi * red.fixed_interface_hz[0])) * red.K
    return red.C.copy()


def unbalance_vectors(cfg: Config) -> tuple[np.ndarray, np.ndarray]:
    """(U_c, U_s): the node unbalances' modal force is Ω² (cos θ U_c + sin θ U_s), each m e at
    its node's x, y turned by its phase."""
    red = reduced(cfg)
    r = cfg.machine.rotor
    n_nodes = fe_rotor(r.finite_elements).n_nodes
    uc, us = np.zeros(red.n), np.zeros(red.n)
    for u in r.unbalance:
        if not 0 <= u.node < n_nodes:
            from ...casefile import ConfigError

            raise ConfigError([("machine.rotor.unbalance.node", u.node,
                                f"a node of the rotor, 0 … {n_nodes - 1}")])
        tx, ty = red.node_displacement(u.node)
        c, s = np.cos(u.phase_rad), np.sin(u.phase_rad)
        uc += u.unbalance_kg_m * (c * tx + s * ty)
        us += u.unbalance_kg_m * (-s * tx + c * ty)
    return uc, us


def gravity_force(cfg: Config) -> np.ndarray:
    """Gravity's lateral part on the reduced coordinates: Tᵀ M_L g (0 for a vertical rotor)."""
    from ...fe import LATERAL

    rot = fe_rotor(cfg.machine.rotor.finite_elements)
    red = reduced(cfg)
    lat = rot.dofs(LATERAL)
    gx, gy, _ = cfg.machine.gravity_vector_m_s2
    g_full = np.zeros(lat.size)
    g_full[0::4], g_full[1::4] = gx, gy
    return red.T.T @ (rot.M[np.ix_(lat, lat)] @ g_full)


def initial_state(cfg: Config) -> np.ndarray:
    """Model B's initial state of the rigid equivalent, its rigid lateral motion moved into the
    reduced coordinates (a rigid motion: the stations' points, the modes at rest); a levitated
    start is the flexible rotor's own synchronous orbit on its AMBs (``flexible.amb``)."""
    eq = rigid_equivalent(cfg)
    y0 = PB.initial_state(eq)
    red = reduced(cfg)
    n = red.n
    q = np.zeros(n)
    qd = np.zeros(n)
    amb = cfg.machine.amb
    if amb is not None and amb.levitated_start:
        from .amb import levitated_state

        q, qd, integrals = levitated_state(cfg)
        for j, (ix, iy) in enumerate(integrals):
            if amb.planes[j].integral_gain_N_per_m_s > 0.0:
                y0[LB.B_QX_J[j]], y0[LB.B_QY_J[j]] = ix, iy
    else:
        for k, st in enumerate(cfg.machine.stations):
            h = st.height_m
            q[2 * k] = y0[LB.B_X0] + h * y0[LB.B_PY]
            q[2 * k + 1] = y0[LB.B_Y0] - h * y0[LB.B_PX]
            qd[2 * k] = y0[LB.B_VX0] + h * y0[LB.B_WY]
            qd[2 * k + 1] = y0[LB.B_VY0] - h * y0[LB.B_WX]
    y0[: LB.B_WY + 1] = 0.0
    return np.concatenate([y0, q, qd, [0.0]])


def absolute_tolerances(cfg: Config) -> np.ndarray:
    eq = rigid_equivalent(cfg)
    base = PB.absolute_tolerances(eq)
    sv = cfg.solver
    n = reduced(cfg).n
    mass = fe_rotor(cfg.machine.rotor.finite_elements).mass_kg
    # A mode's amplitude is a displacement times √(modal mass): its tolerance likewise.
    pos = np.r_[np.full(4, sv.atol_position_m), np.full(n - 4, sv.atol_position_m * mass ** 0.5)]
    vel = np.r_[np.full(4, sv.atol_velocity_m_s), np.full(n - 4, sv.atol_velocity_m_s * mass ** 0.5)]
    return np.concatenate([base, pos, vel, [1.0]])


def initial_mode(y: np.ndarray, p: np.ndarray, inner_ring_speed: float) -> np.ndarray:
    """Model B's modes, the contact flags from the stations' points in the reduced
    coordinates."""
    mode = PB.initial_mode(y, p, inner_ring_speed)
    fy = int(p[LB.PB_FLEX_Y])
    for k in range(LB.N_ST):
        play = p[LB.PB_CLEAR_K[k]] + 0.5 * p[LB.PB_ROW + k * ROW_SIZE + R_PD]  # the kernel's
        mode[LB.MB_RC_K[k]] = 1 if np.hypot(y[fy + 2 * k], y[fy + 2 * k + 1]) > play else 0
    return mode
