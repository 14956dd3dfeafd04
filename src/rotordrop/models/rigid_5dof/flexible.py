"""Model flexible on model B's kernels: the lateral motion as a finite-element shaft's reduced
coordinates (model.md §13), M_r q̈ + (C_r + Ω G_r) q̇ + K_r q = F, with the stations' x, y as
the first four coordinates (Craig–Bampton's boundary), so that the contact reads its journal
points directly and its forces enter at them.

The parameter block at ``p[PB_FLEX_P]`` holds M_r⁻¹, K_r, C_r, G_r (n × n, row by row), the
unbalance's vectors U_c, U_s (the modal force is Ω² (cos θ U_c + sin θ U_s)), gravity's
lateral modal force, and each AMB plane's rows of T (its node's x and y, n each; zeros without
AMBs); the states at ``y[PB_FLEX_Y]`` are q, q̇ and the shaft's damping energy.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit
from ..common.physics import amb_decay, amb_force
from .layout import (
    B_QX_J,
    B_QY_J,
    N_AMB_PLANES,
    PB_AMB_BX_J,
    PB_AMB_BY_J,
    PB_AMB_C_J,
    PB_AMB_FAIL_X_J,
    PB_AMB_FAIL_Y_J,
    PB_AMB_K_J,
    PB_AMB_KI_J,
    PB_AMB_KPM_J,
    PB_AMB_ON_J,
    PB_AMB_T_FAIL,
    PB_AMB_TAU,
    PB_FLEX_N,
    PB_FLEX_P,
    PB_FLEX_Y,
)


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def flex_sizes(p: np.ndarray) -> tuple[int, int, int]:
    """(n, index of q in the state, index of the block in the parameters)."""
    return int(p[PB_FLEX_N]), int(p[PB_FLEX_Y]), int(p[PB_FLEX_P])


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def flex_point(y: np.ndarray, p: np.ndarray, k: int) -> tuple[float, float, float, float]:
    """Station k's journal point (x, y, ẋ, ẏ): the reduced coordinates 2k, 2k + 1."""
    n, fy, _ = flex_sizes(p)
    return y[fy + 2 * k], y[fy + 2 * k + 1], y[fy + n + 2 * k], y[fy + n + 2 * k + 1]


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def flex_mobility(p: np.ndarray, k: int, j: int, tkx: float, tky: float, tjx: float,
                  tjy: float) -> float:
    """t_kᵀ W_kj t_j: the acceleration of station k's point along t_k per unit force at
    station j along t_j, W_kj the stations' 2 × 2 block of M_r⁻¹."""
    n, _, fp = flex_sizes(p)
    a, b = 2 * k, 2 * j
    w_xx = p[fp + a * n + b]
    w_xy = p[fp + a * n + b + 1]
    w_yx = p[fp + (a + 1) * n + b]
    w_yy = p[fp + (a + 1) * n + b + 1]
    return tkx * (w_xx * tjx + w_xy * tjy) + tky * (w_yx * tjx + w_yy * tjy)


@njit(cache=True, borrowed=True, error_model="numpy")
def flex_forces(y: np.ndarray, p: np.ndarray, spin_angle: float, spin: float,
                f0x: float, f0y: float, f1x: float, f1y: float, work: np.ndarray,
                w_f: int) -> None:
    """The modal forces with every friction force 0 into ``work[w_f:]``: Ω² (cos θ U_c +
    sin θ U_s) + F_g − K_r q − (C_r + Ω G_r) q̇ + the stations' normal forces (f0x, f0y),
    (f1x, f1y) on their boundary coordinates."""
    n, fy, fp = flex_sizes(p)
    nn = n * n
    iK, iC, iG = fp + nn, fp + 2 * nn, fp + 3 * nn
    iUc, iUs, iGv = fp + 4 * nn, fp + 4 * nn + n, fp + 4 * nn + 2 * n
    o2 = spin * spin
    ct = np.cos(spin_angle)
    st = np.sin(spin_angle)
    for i in range(n):
        acc = o2 * (ct * p[iUc + i] + st * p[iUs + i]) + p[iGv + i]
        for j in range(n):
            acc -= (p[iK + i * n + j] * y[fy + j]
                    + (p[iC + i * n + j] + spin * p[iG + i * n + j]) * y[fy + n + j])
        work[w_f + i] = acc
    work[w_f] += f0x
    work[w_f + 1] += f0y
    work[w_f + 2] += f1x
    work[w_f + 3] += f1y


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def amb_plane_force(j: int, wx: float, wy: float, vx: float, vy: float, e: float,
                    y: np.ndarray, p: np.ndarray) -> tuple[float, float]:
    """Radial AMB plane j's force (g_x, g_y) at its displacement (wx, wy) moving at (vx, vy),
    ``e`` the share its failure leaves (model.md Eq. 2.3a): a failed axis decays, the static
    force is fed forward or the PID integrator's (which then carries the weight). The one law
    of a plane, for the rigid rotor's planes (at heights) and a flexible one's (at nodes)."""
    ex = e if p[PB_AMB_FAIL_X_J[j]] == 1.0 else 1.0
    ey = e if p[PB_AMB_FAIL_Y_J[j]] == 1.0 else 1.0
    k, c, kpm, ki = p[PB_AMB_K_J[j]], p[PB_AMB_C_J[j]], p[PB_AMB_KPM_J[j]], p[PB_AMB_KI_J[j]]
    bx = p[PB_AMB_BX_J[j]] if ki == 0.0 else -ki * y[B_QX_J[j]]
    by = p[PB_AMB_BY_J[j]] if ki == 0.0 else -ki * y[B_QY_J[j]]
    return amb_force(wx, vx, k, c, bx, kpm, ex), amb_force(wy, vy, k, c, by, kpm, ey)


@njit(cache=True, borrowed=True, error_model="numpy")
def flex_amb_forces(t: float, y: np.ndarray, p: np.ndarray, work: np.ndarray, w_f: int
                    ) -> tuple[float, float, float, float, float]:
    """The radial AMBs' forces on a flexible rotor (model.md Eq. 2.3a at each plane's node,
    Eq. 13.2) added to the modal forces at ``work[w_f:]`` as T_jᵀ (g_x, g_y); returns their
    power and the PID integrators' rates (plane 0's x, y, plane 1's x, y): the planes'
    displacements."""
    n, fy, fp = flex_sizes(p)
    i_t = fp + 4 * n * n + 3 * n
    e = amb_decay(t, p[PB_AMB_T_FAIL], p[PB_AMB_TAU])
    power = 0.0
    q0x = q0y = q1x = q1y = 0.0
    for j in range(N_AMB_PLANES):
        if p[PB_AMB_ON_J[j]] != 1.0:
            continue
        tx, ty = i_t + 2 * j * n, i_t + (2 * j + 1) * n
        wx = wy = vx = vy = 0.0
        for i in range(n):
            wx += p[tx + i] * y[fy + i]
            wy += p[ty + i] * y[fy + i]
            vx += p[tx + i] * y[fy + n + i]
            vy += p[ty + i] * y[fy + n + i]
        gx, gy = amb_plane_force(j, wx, wy, vx, vy, e, y, p)
        ki = p[PB_AMB_KI_J[j]]
        for i in range(n):
            work[w_f + i] += p[tx + i] * gx + p[ty + i] * gy
        if ki != 0.0:
            if j == 0:
                q0x, q0y = wx, wy
            else:
                q1x, q1y = wx, wy
        power += gx * vx + gy * vy
    return power, q0x, q0y, q1x, q1y


@njit(cache=True, borrowed=True, error_model="numpy")
def flex_accelerate(p: np.ndarray, work: np.ndarray, w_f: int, w_a: int) -> None:
    """q̈ = M_r⁻¹ times the modal forces at ``work[w_f:]``, into ``work[w_a:]``."""
    n, _, fp = flex_sizes(p)
    for i in range(n):
        acc = 0.0
        for j in range(n):
            acc += p[fp + i * n + j] * work[w_f + j]
        work[w_a + i] = acc


@njit(cache=True, borrowed=True, error_model="numpy")
def flex_equations(y: np.ndarray, p: np.ndarray, spin_angle: float, spin: float,
                   g0x: float, g0y: float, g1x: float, g1y: float, work: np.ndarray, w_a: int,
                   dy: np.ndarray) -> float:
    """q̇, q̈ (the free acceleration plus the stations' friction forces (g0x, g0y), (g1x, g1y)
    through M_r⁻¹) and the shaft's damping power q̇ᵀ C_r q̇ into ``dy``; returns the
    unbalance's power."""
    n, fy, fp = flex_sizes(p)
    nn = n * n
    iC = fp + 2 * nn
    iUc, iUs = fp + 4 * nn, fp + 4 * nn + n
    o2 = spin * spin
    ct = np.cos(spin_angle)
    st = np.sin(spin_angle)
    p_unb = 0.0
    p_damp = 0.0
    for i in range(n):
        acc = (work[w_a + i] + p[fp + i * n] * g0x + p[fp + i * n + 1] * g0y
               + p[fp + i * n + 2] * g1x + p[fp + i * n + 3] * g1y)
        dy[fy + i] = y[fy + n + i]
        dy[fy + n + i] = acc
        v = y[fy + n + i]
        p_unb += o2 * (ct * p[iUc + i] + st * p[iUs + i]) * v
        for j in range(n):
            p_damp += v * p[iC + i * n + j] * y[fy + n + j]
    dy[fy + 2 * n] = p_damp
    return p_unb
