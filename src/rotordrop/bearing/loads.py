"""Compiled internal-load kernels: bearing deflection → contact forces.

The paper computes the auxiliary-bearing force from its deflection ("the calculation process is
reversed", Sun et al. 2021 §1), along the Okamoto (2003) chain that model.md §4 maps to
Harris & Kotzalas (2007): loaded contact angle → load-distribution factor ε → Sjövall
integrals → F_r, F_a. These functions are called at every right-hand-side evaluation of the
touchdown solver: scalars in, scalars out, no allocation.

Each kernel reads a row's constants from ``p[off + R_*]`` (see :mod:`.layout`).
"""

from __future__ import annotations

import numpy as np

from .._jit import njit
from .layout import R_AA0, R_ALPHA0, R_AR0, R_EPS_MODE, R_KN, R_SG, R_Z
from .sjovall import sjovall_from_u


@njit(cache=True, borrowed=True, error_model="numpy")
def free_groove_offsets(SG: float, alpha0: float) -> tuple[float, float]:
    """(S_G cos α_c, S_G sin α_c): the radial and axial distance of the groove curvature centres
    of the unloaded row (model.md Eq. 4.6 at δ = 0). A row's kernel block holds them
    (``R_AR0``, ``R_AA0``), so that the right-hand side takes no cosine of a constant."""
    return SG * np.cos(alpha0), SG * np.sin(alpha0)


@njit(cache=True, borrowed=True, error_model="numpy")
def groove_centre_offsets(dr: float, da: float, Ar0: float, Aa0: float) -> tuple[float, float]:
    """Radial and axial distance of the groove curvature centres at the most loaded ball.

    A_r = S_G cos α_c + δ_r,  A_a = S_G sin α_c + δ_a (model.md Eq. 4.6 at ψ = 0; ``Ar0``,
    ``Aa0`` from :func:`free_groove_offsets`), with A_a clipped at zero: the ball cannot pass
    through the groove bottom (model.md §4.7).
    """
    Ar = Ar0 + dr
    Aa = Aa0 + da
    if Aa < 0.0:
        Aa = 0.0
    return Ar, Aa


@njit(cache=True, borrowed=True, error_model="numpy")
def loaded_contact_angle(dr: float, da: float, SG: float, alpha0: float) -> float:
    """α'_c = atan2(S_G sin α_c + δ_a, S_G cos α_c + δ_r) (model.md Eq. 4.7)."""
    Ar0, Aa0 = free_groove_offsets(SG, alpha0)
    Ar, Aa = groove_centre_offsets(dr, da, Ar0, Aa0)
    return np.arctan2(Aa, Ar)


@njit(cache=True, borrowed=True, error_model="numpy")
def max_ball_deflection(dr: float, da: float, SG: float, alpha0: float) -> float:
    """δ_max = √(A_r² + A_a²) − S_G of the most loaded ball (model.md Eq. 4.7)."""
    Ar0, Aa0 = free_groove_offsets(SG, alpha0)
    Ar, Aa = groove_centre_offsets(dr, da, Ar0, Aa0)
    return np.sqrt(Ar * Ar + Aa * Aa) - SG


@njit(cache=True, borrowed=True, error_model="numpy")
def load_distribution_u(dr: float, da: float, SG: float, Ar0: float, Aa0: float, mode: float,
                        dAr: float = 0.0, dAa: float = 0.0, dSG: float = 0.0) -> float:
    """u = ε/(1+ε) of the load-distribution factor, 0 when the row carries nothing.

    mode 0: classical ε = ½(1 + δ_a tan α'_c / δ_r) (model.md Eq. 4.9; Okamoto Eq. 10-3).
    mode 1: ε = δ_max/(δ_max − δ(π)) with δ(π) from the exact geometry (model.md §4.4, the
    better-conditioned alternative; NSK CAT E728g §5 defines ε this way for ε ≥ 1).
    Working in u avoids the ε → ∞ of a pure axial deflection. ``Ar0``, ``Aa0``: the free
    offsets (:func:`free_groove_offsets`).

    ``dAr``, ``dAa``, ``dSG``: a thermal growth of the row (model.md §12.4): the groove
    curvature centres' radial and axial distance grown by dAr, dAa and their free distance S_G
    by dSG. In mode 0 their approach along the loaded contact normal, dAr cos α'_c + dAa sin α'_c
    − dSG, is a uniform part of every ball's deflection, as δ_a sin α'_c is; 0 leaves u exactly
    what it was.
    """
    Ar, Aa = groove_centre_offsets(dr, da, Ar0, Aa0)
    Ar += dAr
    Aa += dAa
    if Aa < 0.0:
        Aa = 0.0
    if mode == 0.0:
        if Ar <= 0.0:
            return 0.0  # a groove grown past its own centre (no loaded contact angle)
        # ε/(1+ε) = num/(num + 2δ_r) with num = δ_r + δ_a tan α'_c, both sides taken times
        # A_r (tan α'_c = A_a/A_r, A_r > 0): one division where the quotients needed three
        num = dr * Ar + da * Aa
        if dAr != 0.0 or dAa != 0.0 or dSG != 0.0:
            # the approach over cos α'_c, as δ_a tan α'_c is δ_a sin α'_c over cos α'_c
            num += dAr * Ar + dAa * Aa - dSG * np.sqrt(Ar * Ar + Aa * Aa)
        if num <= 0.0:
            return 0.0
        return num / (num + 2.0 * dr * Ar)
    dmax = np.sqrt(Ar * Ar + Aa * Aa) - SG - dSG
    Ar_pi = Ar0 - dr + dAr
    dpi = np.sqrt(Ar_pi * Ar_pi + Aa * Aa) - SG - dSG
    den = 2.0 * dmax - dpi
    if dmax <= 0.0 or den <= 0.0:
        return 0.0
    return dmax / den


@njit(cache=True, borrowed=True, error_model="numpy")
def row_forces_sjovall(dr: float, da: float, p: np.ndarray, off: int, dAr: float = 0.0,
                       dAa: float = 0.0, dSG: float = 0.0) -> tuple[float, float, float]:
    """(F_r, F_a, Q_max) of one row for radial deflection δ_r and axial deflection δ_a.

    Q_max = K_n δ_max^(3/2), F_r = Z Q_max J_r(ε) cos α'_c, F_a = Z Q_max J_a(ε) sin α'_c
    (model.md Eq. 4.11; Okamoto Eqs. 10-35, 10-37). F_r acts on the journal towards the
    bearing axis, F_a along +Z. A negative δ_r counts as zero: the ring is only pushed.
    ``dAr``, ``dAa``, ``dSG``: the row's thermal growth (:func:`load_distribution_u`); with
    them the row may carry load at δ_r = δ_a = 0 (a preload).
    """
    if dr < 0.0:
        dr = 0.0
    SG = p[off + R_SG]
    Ar0 = p[off + R_AR0]
    Aa0 = p[off + R_AA0]
    Ar, Aa = groove_centre_offsets(dr, da, Ar0, Aa0)
    Ar += dAr
    Aa += dAa
    if Aa < 0.0:
        Aa = 0.0
    A = np.sqrt(Ar * Ar + Aa * Aa)
    dmax = A - SG - dSG
    if dmax <= 0.0:
        return 0.0, 0.0, 0.0
    u = load_distribution_u(dr, da, SG, Ar0, Aa0, p[off + R_EPS_MODE], dAr, dAa, dSG)
    if u <= 0.0:
        return 0.0, 0.0, 0.0
    jr, ja = sjovall_from_u(u)
    Qmax = p[off + R_KN] * dmax * np.sqrt(dmax)
    ZQ_A = p[off + R_Z] * Qmax / A  # the load along the contact normal, over its length
    return ZQ_A * jr * Ar, ZQ_A * ja * Aa, Qmax


@njit(cache=True, borrowed=True, error_model="numpy")
def row_forces_per_ball(
    dr: float, da: float, p: np.ndarray, off: int, phase_rad: float, dAr: float = 0.0,
    dAa: float = 0.0, dSG: float = 0.0,
) -> tuple[float, float, float]:
    """(F_r, F_a, Q_max) by summing every ball's exact geometry (model.md Eq. 4.6).

    Ball j sits at ψ_j = phase + 2πj/Z from the radial-deflection direction; its deflection is
    δ_j = √(A_r(ψ_j)² + A_a²) − S_G and its load K_n δ_j^(3/2) acts along its own contact angle.
    ``dAr``, ``dAa``, ``dSG``: the row's thermal growth (model.md §12.4), exact here.
    """
    if dr < 0.0:
        dr = 0.0
    SG = p[off + R_SG]
    alpha0 = p[off + R_ALPHA0]
    Kn = p[off + R_KN]
    nb = int(p[off + R_Z] + 0.5)
    Aa = SG * np.sin(alpha0) + da + dAa
    if Aa < 0.0:
        Aa = 0.0
    Fr = 0.0
    Fa = 0.0
    Qmax = 0.0
    for j in range(nb):
        psi = phase_rad + 2.0 * np.pi * j / nb
        Ar = SG * np.cos(alpha0) + dr * np.cos(psi) + dAr
        A = np.sqrt(Ar * Ar + Aa * Aa)
        d = A - SG - dSG
        if d > 0.0:
            Q = Kn * d * np.sqrt(d)
            Fr += Q * Ar / A * np.cos(psi)
            Fa += Q * Aa / A
            if Q > Qmax:
                Qmax = Q
    return Fr, Fa, Qmax


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def row_forces(
    dr: float, da: float, p: np.ndarray, off: int, method: int, dAr: float = 0.0,
    dAa: float = 0.0, dSG: float = 0.0,
) -> tuple[float, float, float]:
    """Row forces by the Sjövall procedure (method 0) or the per-ball summation (method 1)."""
    if method == 1:
        return row_forces_per_ball(dr, da, p, off, 0.0, dAr, dAa, dSG)
    return row_forces_sjovall(dr, da, p, off, dAr, dAa, dSG)


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def pair_forces(
    dr: float, da: float, p: np.ndarray, off: int, method: int, dAr: float = 0.0,
    dAa: float = 0.0, dSG: float = 0.0,
) -> tuple[float, float, float, float, float, float, float]:
    """Duplex back-to-back pair: (F_n, F_z, F_rA, F_aA, F_rB, F_aB, Q_max) (model.md Eq. 4.12).

    Both rows share δ_r; row A takes δ_a and row B −δ_a, so their induced thrusts cancel at
    δ_a = 0. F_z = F_aA − F_aB is the net axial force on the journal (signed here; the
    end-face contact clips it at zero because a face can only push). ``dAr``, ``dAa``, ``dSG``:
    the rows' thermal growth (model.md §12.4), the same in both: the pair's rows are held
    against each other, so a growth that closes them is a preload.
    """
    frA, faA, qa = row_forces(dr, da, p, off, method, dAr, dAa, dSG)
    frB, faB, qb = row_forces(dr, -da, p, off, method, dAr, dAa, dSG)
    return frA + frB, faA - faB, frA, faA, frB, faB, max(qa, qb)


@njit(cache=True, error_model="numpy")
def row_forces_array(
    dr: np.ndarray, da: np.ndarray, p: np.ndarray, off: int, method: int, pair: bool
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Vectorised row or pair forces for tables and plots: (F_r or F_n, F_a or F_z, Q_max)."""
    n = dr.size
    fr = np.empty(n)
    fa = np.empty(n)
    q = np.empty(n)
    for i in range(n):
        if pair:
            a, b, _, _, _, _, qm = pair_forces(dr[i], da[i], p, off, method)
            fr[i] = a
            fa[i] = b
            q[i] = qm
        else:
            fr[i], fa[i], q[i] = row_forces(dr[i], da[i], p, off, method)
    return fr, fa, q
