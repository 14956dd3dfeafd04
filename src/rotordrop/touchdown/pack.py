"""Config → flat float64 kernel arrays (parameters, initial state, tolerances, solver): the
solver's vector here, the model's arrays from its packer (``rotordrop.models.PACKERS``)."""

from __future__ import annotations

import numpy as np

from ..config import STEP_CAPS, Config, stations
from ..config_v1 import shown_key
from ..models import get_packer
from ..models.common import layout as L
from ..solver import layout as S


def pack_parameters(cfg: Config, *, with_bearings: bool = True) -> np.ndarray:
    """The parameter vector of the case's model (its packer's ``parameters``).

    ``with_bearings=False`` leaves the bearing row blocks (Hertz and Sjövall constants) at zero:
    enough for the geometry (the contact flags at the start), and much cheaper to build."""
    return get_packer(cfg.model).parameters(cfg, with_bearings=with_bearings)


def state_fields(cfg: Config):
    """The case's state (a model's own, and the thermal networks' where the case has them)."""
    return get_packer(cfg.model).state_fields(cfg)


def mode_fields(cfg: Config):
    return get_packer(cfg.model).MODE_FIELDS


def n_error_states(cfg: Config) -> int:
    """The error-controlled prefix of the state: a packer's ``n_error_states(cfg)`` where the
    case decides it (model B's supports), else its ``N_ERR``."""
    packer = get_packer(cfg.model)
    f = getattr(packer, "n_error_states", None)
    return packer.N_ERR if f is None else f(cfg)


def state_index(cfg: Config, name: str) -> int:
    return [f[0] for f in state_fields(cfg)].index(name)


def initial_state(cfg: Config) -> np.ndarray:
    return get_packer(cfg.model).initial_state(cfg)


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
    sts = stations(cfg)
    amb = getattr(cfg.machine, "amb", None)
    for st in sts:
        if flags.get(L.station_slot("radial_contact", st.index)) == 1:
            name = "the AB" if len(sts) == 1 else f"the {st.name} AB"
            c = st.clearance_m
            if amb is not None and amb.levitated_start:
                # The start is the AMBs' unbalance orbit, not a state the user gave.
                out.append(("machine.amb.levitated_start", True, f"the rotor's unbalance orbit "
                            f"on its AMBs at Ω(0) = {s.spin_speed_rad_s:.6g} rad/s reaches "
                            f"beyond {name}'s radial clearance {c:.6g} m: the AMBs cannot hold "
                            "this unbalance at this speed (stiffer or better damped AMBs, less "
                            "unbalance, another speed, or levitated_start = false)"))
                continue
            value = {"x_m": s.x_m, "y_m": s.y_m}
            if cfg.model in ("rigid_5dof", "flexible"):
                value |= {"tilt_x_rad": s.tilt_x_rad, "tilt_y_rad": s.tilt_y_rad}
            out.append(("initial_state", value, f"the rotor starts inside {name}: its AB point "
                        f"lies beyond the radial clearance {c:.6g} m{hint}"))
    if flags.get("axial_contact") == 1:
        out.append(("initial_state.z_m", s.z_m, f"must be >= -axial_gap_m = "
                    f"{-cfg.machine.axial.gap_m:.6g} m (the end face){hint}"))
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
    return int(np.floor(cfg.stop.t_end_s * cfg.output.rate_hz + 1e-9)) + 2


def output_plan_problems(cfg: Config) -> list[tuple[str, object, str]]:
    """(key, value, allowed) for an output plan the run cannot hold, or one too coarse for the
    metrics it feeds."""
    from .whirl import filter_length_s

    rate = cfg.output.rate_hz
    n_out = n_output_samples(cfg)
    columns = len(state_fields(cfg)) + L.N_OBS + len(mode_fields(cfg)) + L.N_PEAK
    need = n_out * columns * 8
    out: list[tuple[str, object, str]] = []
    if need > MAX_OUTPUT_BYTES:
        out.append((shown_key(cfg, "output.rate_hz"), rate, f"with stop.t_end_s = {cfg.stop.t_end_s:g} s "
                    f"the output would hold {need / 1024**3:.1f} GiB of samples (at most "
                    f"{MAX_OUTPUT_BYTES / 1024**3:.0f} GiB); lower the rate or the end time"))
    min_rate = MIN_SAMPLES_PER_WHIRL_FILTER / filter_length_s(cfg)
    if rate < min_rate:
        out.append((shown_key(cfg, "output.rate_hz"), rate, f"must be >= {min_rate:.4g} Hz: the whirl "
                    f"verdict averages over {filter_length_s(cfg) * 1e3:.3g} ms (one spin period) "
                    f"and needs {MIN_SAMPLES_PER_WHIRL_FILTER} samples in it"))
    return out


def absolute_tolerances(cfg: Config) -> np.ndarray:
    return get_packer(cfg.model).absolute_tolerances(cfg)


def step_policy(cfg: Config) -> tuple[str, float, float]:
    """(frame, max step in contact [s], contact period fraction) a case's steps are taken with:
    ``solver.frame`` with "auto" resolved ("spin" for a model that declares ``SPIN_FRAME`` with
    gravity along the spin axis, else "inertial"), and the caps the case sets or the frame's."""
    sv = cfg.solver
    frame = sv.frame
    if frame == "auto":
        gx, gy, _ = cfg.machine.gravity_vector_m_s2
        turns = getattr(get_packer(cfg.model), "SPIN_FRAME", False)
        frame = "spin" if turns and not (gx or gy) else "inertial"
    h, fraction = STEP_CAPS[frame]
    return (frame, h if sv.max_step_contact_s is None else sv.max_step_contact_s,
            fraction if sv.contact_period_fraction is None else sv.contact_period_fraction)


def solver_vector(cfg: Config) -> np.ndarray:
    """The solver's settings and stop rules (``solver.layout.SV_*``)."""
    sv = cfg.solver
    frame, h_contact, fraction = step_policy(cfg)
    return S.solver_vector(
        rtol=sv.rtol, h_max_free=sv.max_step_free_s, h_max_contact=h_contact,
        contact_fraction=fraction, h_min=sv.min_step_s,
        max_steps=sv.max_steps, output_dt=1.0 / cfg.output.rate_hz,
        frame_factor=1.0 if frame == "spin" else 0.0,
        stick_velocity=sv.stick_velocity_m_s, n_error_states=n_error_states(cfg),
        force_stop=np.inf if cfg.stop.max_normal_force_N is None else cfg.stop.max_normal_force_N,
        stop_out_of_validity=cfg.stop.stop_out_of_validity,
        error_tail=getattr(get_packer(cfg.model), "error_tail", lambda c: (0, 0))(cfg),
        **({} if cfg.stop.min_spin_speed_rad_s is None else {
            "floor_state": get_packer(cfg.model).SPIN_STATE,
            "floor_value": cfg.stop.min_spin_speed_rad_s}))


def initial_mode(y: np.ndarray, p: np.ndarray, inner_ring_speed: float,
                 model: str = "rigid_3dof") -> np.ndarray:
    """Contact flags from geometry; ring stuck if at rest, else rotating its way."""
    return get_packer(model).initial_mode(y, p, inner_ring_speed)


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
