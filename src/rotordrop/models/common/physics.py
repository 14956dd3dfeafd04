"""The touchdown model's equations, one compiled function each (model.md §2-§7).

These are the only definitions of the rotor, contact, damping and friction laws: the
right-hand side, the tests and the post-processing all call them.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit
from ...bearing.torque import load_torque_Nm, viscous_torque_Nm


@njit(cache=True, borrowed=True, error_model="numpy")
def unbalance_force(U: float, spin_speed: float, spin_angle: float) -> tuple[float, float]:
    """AB-plane unbalance ("centrifugal") force U Ω² (cos θ, sin θ) (model.md Eq. 2.9).

    The U Ω̇ term is dropped: the reconstruction calls it negligible, and keeping it would tie
    the lateral equation to the spin acceleration inside the stick solve.
    """
    f = U * spin_speed * spin_speed
    return f * np.cos(spin_angle), f * np.sin(spin_angle)


@njit(cache=True, borrowed=True, error_model="numpy")
def polar_kinematics(x: float, y: float, vx: float, vy: float) -> tuple[float, float, float, float, float]:
    """(r, n_x, n_y, ṙ, r α̇) of an AB-plane point: eccentricity, its unit normal, radial rate and
    tangential speed (model.md Eq. 1.2); at r = 0 the normal is +x and both rates are 0."""
    r = np.sqrt(x * x + y * y)
    if r > 0.0:
        inv_r = 1.0 / r  # one division for the four: they start every contact's chain
        return r, x * inv_r, y * inv_r, (x * vx + y * vy) * inv_r, (x * vy - y * vx) * inv_r
    return r, 1.0, 0.0, 0.0, 0.0


@njit(cache=True, borrowed=True, error_model="numpy")
def lateral_acceleration_model_a(
    Fx: float, Fy: float, vx: float, vy: float, M_e: float, G: float
) -> tuple[float, float]:
    """Model A: M_e ẍ + G ẏ = F_x, M_e ÿ − G ẋ = F_y with M_e = J_d/l², G = J_pΩ/l² (Eq. 2.2)."""
    return (Fx - G * vy) / M_e, (Fy + G * vx) / M_e


@njit(cache=True, borrowed=True, error_model="numpy")
def sliding_velocity(
    r_alpha_dot: float, journal_radius: float, spin_speed: float, ring_radius: float,
    ring_speed: float,
) -> float:
    """Δv = r α̇ + (d_R/2) Ω − (d_i/2) β̇, rotor surface minus ring surface (model.md Eq. 3.3)."""
    return r_alpha_dot + journal_radius * spin_speed - ring_radius * ring_speed


@njit(cache=True, borrowed=True, error_model="numpy")
def face_slip_velocity(face_radius: float, spin_speed: float, ring_speed: float) -> float:
    """End-face slip v_e = R_e (Ω − β̇) (model.md §6.4, default ASSUMPTION)."""
    return face_radius * (spin_speed - ring_speed)


@njit(cache=True, borrowed=True, error_model="numpy")
def sopanen_force_ratio(
    deflection: float, deflection_rate: float, c_d: float, exponent: float = 1.5
) -> float:
    """F / F_el = max(1 + c_d n δ̇/δ, 0) of Eq. 5.1 (with k = n F_el/δ); 0 for δ ≤ 0.

    For a constant exponent n (balls, rollers) it needs the deflection and its rate alone, not
    the elastic force: a caller that shares the damped load among a bearing's rows (the ring
    torque, model.md §7.1) has it without waiting for the load model, which keeps a division
    off the right-hand side's longest chain.
    """
    if deflection <= 0.0:
        return 0.0
    ratio = 1.0 + c_d * exponent * deflection_rate / deflection
    return ratio if ratio > 0.0 else 0.0


@njit(cache=True, borrowed=True, error_model="numpy")
def sopanen_damped_force(
    elastic_force: float, deflection: float, deflection_rate: float, c_d: float,
    exponent: float = 1.5,
) -> tuple[float, float]:
    """F = max(F_el + c_d k δ̇, 0) with k = n F_el/δ; returns (F, k) (model.md Eq. 5.1).

    Sopanen & Mikkola (2003) after Krämer (1993): damping proportional to the linearised
    Hertz stiffness (n = 3/2 of point contact; 10/9 of a roller's line contact, δ then the
    rollers' compression, model.md §14); the clip at zero forbids adhesion. F is taken as
    F_el times :func:`sopanen_force_ratio`.
    """
    if deflection <= 0.0 or elastic_force <= 0.0:
        return 0.0, 0.0
    return (elastic_force * sopanen_force_ratio(deflection, deflection_rate, c_d, exponent),
            exponent * elastic_force / deflection)


@njit(cache=True, borrowed=True, error_model="numpy")
def coulomb_slip_force(mu: float, normal_force: float, slip_direction: float) -> float:
    """Kinetic Coulomb friction −μ N sgn(slip) on the faster body (model.md Eq. 6.1, 6.5, 6.6)."""
    return -mu * normal_force * slip_direction


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def axial_cylinder_friction(
    active: bool, mode: int, mass: float, vz: float, gravity: float, face_force: float,
    tau: float, normal_force: float, mu: float, mu_s: float, hyst: float,
    housing_inv_mass: float, housing_force: float,
) -> tuple[float, float]:
    """(F_zr, stick margin) of the axial friction at the cylinder (model.md §6.3): the force that
    holds ż at 0 (Baumgarte-corrected) while stuck, −μ N sgn(ż) while slipping; nothing, and a
    margin of 1, while it is not active. ``normal_force``: the radial load of every AB in
    contact.

    On an axially supported housing (``housing_inv_mass`` 1/m_h > 0, ``housing_force`` its
    support's force on it, ``vz`` then the rotor's velocity relative to it) the stuck force
    holds the relative rate at 0: the friction and the face force act on both bodies."""
    if not active:
        return 0.0, 1.0
    if mode == 0:
        if housing_inv_mass == 0.0:
            f = -mass * vz / tau + mass * gravity - face_force
        else:
            w = 1.0 / mass + housing_inv_mass
            f = (-vz / tau + gravity - face_force * w + housing_force * housing_inv_mass) / w
        return f, mu_s * normal_force * (1.0 + hyst) - abs(f)
    return coulomb_slip_force(mu, normal_force, mode), 1.0


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def amb_decay(t: float, failure_time: float, decay_time: float) -> float:
    """The share of a failing AMB's force left at t: 1 before t_f, then exp(−(t − t_f)/τ) (the
    coil currents' decay after a power loss; τ = 0: lost at once) (model.md Eq. 2.3a)."""
    if t < failure_time:
        return 1.0
    if decay_time <= 0.0:
        return 0.0
    return np.exp(-(t - failure_time) / decay_time)


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def amb_force(w: float, w_dot: float, stiffness: float, damping: float, bias: float,
              residual_stiffness: float, share: float) -> float:
    """One axis of a radial AMB plane (or the thrust AMB) at displacement w moving at ẇ: the
    linearised closed-loop force −k w − c ẇ plus its static force (fed forward, or the integral
    action's −k_i ∫w dt), times the share left (``amb_decay``), and the permanent-magnet bias's
    negative stiffness +k_pm w as the control force goes (Schweitzer & Maslen 2009, the
    linearised bearing force under a PID law; model.md Eq. 2.3a)."""
    return share * (bias - stiffness * w - damping * w_dot) + (1.0 - share) * residual_stiffness * w


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def spin_drag_torque(spin_speed: float, constant: float, linear: float, quadratic: float) -> float:
    """The drag torque on the spin, −(T_0 sgn Ω + c_1 Ω + c_2 Ω |Ω|) (model.md Eq. 2.7d): the
    machine's own losses (seals, eddy currents, windage; windage ∝ Ω² as for a cylinder in
    turbulent flow), always against the spin."""
    s = 1.0 if spin_speed > 0.0 else (-1.0 if spin_speed < 0.0 else 0.0)
    return -(constant * s + linear * spin_speed + quadratic * spin_speed * abs(spin_speed))


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def support_force(
    x: float, y: float, vx: float, vy: float, stiffness: float, damping: float, gap: float,
    cubic: float,
) -> tuple[float, float]:
    """(F_x, F_y) of a bearing's support on its housing displaced by (x, y) at (vx, vy): a linear
    damper −c_s v throughout (a squeeze-film damper in its clearance), and a spring that engages
    beyond the radial play g, −(k_s δ + k_3 δ³) r̂ with δ = max(|r| − g, 0): a Kelvin–Voigt
    mount (spring steel, an elastomer ring with its cubic term) with a play (model.md §12)."""
    fx = -damping * vx
    fy = -damping * vy
    r = np.sqrt(x * x + y * y)
    d = r - gap
    if d > 0.0 and r > 0.0:
        f = (stiffness + cubic * d * d) * d / r
        fx -= f * x
        fy -= f * y
    return fx, fy


def support_rest_deflection(stiffness: float, cubic: float, weight: float) -> float:
    """The spring deflection δ ≥ 0 under which a support carries ``weight`` (its housing's
    lateral weight): the root of k_s δ + k_3 δ³ = W (``support_force``'s spring at rest)."""
    if weight <= 0.0:
        return 0.0
    if cubic == 0.0:
        return weight / stiffness
    roots = np.roots([cubic, 0.0, stiffness, -weight])  # one real root: the spring stiffens
    return float(max(r.real for r in roots if abs(r.imag) < 1e-9 * max(abs(r.real), 1e-300)))


def support_spring_energy(r, stiffness: float, gap: float, cubic: float):
    """The energy stored in a support's spring at radial displacement ``r`` (scalar or array):
    ½ k_s δ² + ¼ k_3 δ⁴, δ = max(r − g, 0); the potential of ``support_force``'s spring."""
    d = np.maximum(np.asarray(r, dtype=float) - gap, 0.0)
    return 0.5 * stiffness * d * d + 0.25 * cubic * d ** 4


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def ring_friction_torque(
    ctf: float, speed_rad_s: float, FrA: float, FaA: float, FrB: float, FaB: float,
    pair: float, p: np.ndarray, off: int,
) -> float:
    """T_IE = c_Tf (T_A + T_B) with each row's own loads (model.md §7.1-7.2, the paper's c_Tf).

    Both rows turn at the same speed, so their viscous parts M0 are equal.
    """
    if ctf == 0.0:
        return 0.0
    m0 = viscous_torque_Nm(speed_rad_s, p, off)
    t = m0 + load_torque_Nm(FrA, FaA, p, off)
    if pair == 1.0:
        t += m0 + load_torque_Nm(FrB, FaB, p, off)
    return ctf * t
