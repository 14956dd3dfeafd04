"""A plain bushing's contact law (model.md §15): the rotor's sleeve, radius R_1, pressed into the
bore of the bushing, radius R_2 = R_1 + ΔR (ΔR the radial clearance), along a length L.

The approach of the two axes under a load P per unit length is that of two elastic cylinders
in line contact (Johnson 1985, Contact Mechanics, Ch. 5, the approach of the axes of two
cylinders), each body compressed by (P h_i / π)(2 ln(4 R_i / a) − 1), h_i = (1 − ν_i²)/E_i:

    δ(P) = (P/π) [h_1 (2 ln(4 R_1/a) − 1) + h_2 (2 ln(4 R_2/a) − 1)]

with Hertz's half-width of a conforming pair a = √(4 P R / (π E*)), 1/R = 1/R_1 − 1/R_2 =
ΔR/(R_1 R_2), 1/E* = h_1 + h_2 (Johnson 1985, §4.3). With R_1 ≈ R_2 it is the internal-contact
law δ = (P/(π E*)) (ln(4π E* ΔR / P) − 1). Its tangent follows in closed form, dδ/dP = δ/P −
1/(π E*), so the contact's stiffness is L/(dδ/dP). Only δ(P) is explicit: the force at a given
approach is found by Newton's method on ln P (a few steps to round-off).

The law is monotone only while its tangent is positive (up to a ≈ 1.5 R_1), and the model's
range ends long before, at a = ``HALF_WIDTH_LIMIT`` R_1. Beyond that point the law is
continued along its tangent there, a straight line: monotone and smooth, so that a drop far
outside the range still gives finite, growing forces (ASSUMPTION; such a drop is outside the
model's range, and its summary says so from the time it left it).
"""

from __future__ import annotations

import numpy as np

from .._jit import njit

# The range of the Hertz contact of a conforming pair: its half-width a small against the
# sleeve's radius (ASSUMPTION, model.md §15: the contact arc 2a/R_1 ≤ 0.5 rad, ~29°).
HALF_WIDTH_LIMIT = 0.25


@njit(cache=True, borrowed=True, error_model="numpy")
def conforming_radius(R1: float, R2: float) -> float:
    """R of a sleeve of radius R_1 in a bore of R_2: 1/R = 1/R_1 − 1/R_2."""
    return R1 * R2 / (R2 - R1)


@njit(cache=True, borrowed=True, error_model="numpy")
def bushing_half_width(P: float, R1: float, R2: float, h1: float, h2: float) -> float:
    """Hertz's half-width a = √(4 P R/(π E*)) (m) of the conforming pair's contact under P per
    length (Johnson 1985, §4.3)."""
    if P <= 0.0:
        return 0.0
    return np.sqrt(4.0 * P * conforming_radius(R1, R2) * (h1 + h2) / np.pi)


@njit(cache=True, borrowed=True, error_model="numpy")
def bushing_approach(P: float, R1: float, R2: float, h1: float, h2: float) -> float:
    """δ (m) of the sleeve's axis towards the bore's under P (N/m) per unit length."""
    if P <= 0.0:
        return 0.0
    a = bushing_half_width(P, R1, R2, h1, h2)
    return P / np.pi * (h1 * (2.0 * np.log(4.0 * R1 / a) - 1.0)
                        + h2 * (2.0 * np.log(4.0 * R2 / a) - 1.0))


@njit(cache=True, borrowed=True, error_model="numpy")
def bushing_pressure_load(p0: float, L: float, R1: float, R2: float, h1: float,
                          h2: float) -> float:
    """The force (N) at which Hertz's p0 = √(F E*/(π L R)) of the conforming pair reaches
    ``p0``: F = π L R p0²/E* (the inverse of ``roller_bearing.line_contact_pressure``)."""
    return np.pi * L * conforming_radius(R1, R2) * p0 * p0 * (h1 + h2)


@njit(cache=True, borrowed=True, error_model="numpy")
def bushing_width_load(L: float, R1: float, R2: float, h1: float, h2: float) -> float:
    """The force (N) at which the contact's half-width reaches ``HALF_WIDTH_LIMIT`` R_1 (the
    inverse of ``bushing_half_width``)."""
    a = HALF_WIDTH_LIMIT * R1
    return L * np.pi * a * a / (4.0 * conforming_radius(R1, R2) * (h1 + h2))


@njit(cache=True, borrowed=True, error_model="numpy")
def bushing_limit_load(p_limit: float, L: float, R1: float, R2: float, h1: float,
                       h2: float) -> float:
    """The force that ends the model's range: p0 at ``p_limit`` or the width limit, whichever
    comes first (model.md §15)."""
    by_p = bushing_pressure_load(p_limit, L, R1, R2, h1, h2)
    by_a = bushing_width_load(L, R1, R2, h1, h2)
    return by_p if by_p < by_a else by_a


@njit(cache=True, borrowed=True, error_model="numpy")
def _width_limit(L: float, R1: float, R2: float, h1: float, h2: float
                 ) -> tuple[float, float, float]:
    """(P_w, δ_w, dδ/dP at P_w): the load per length at a = HALF_WIDTH_LIMIT R_1, where the
    law is continued along its tangent."""
    Pw = bushing_width_load(L, R1, R2, h1, h2) / L
    dw = bushing_approach(Pw, R1, R2, h1, h2)
    return Pw, dw, dw / Pw - (h1 + h2) / np.pi


@njit(cache=True, borrowed=True, error_model="numpy")
def bushing_force(delta: float, L: float, R1: float, R2: float, h1: float,
                  h2: float) -> tuple[float, float]:
    """(F, k): the force (N) of the contact at approach δ (m) and its tangent stiffness dF/dδ
    (N/m), the inverse of ``bushing_approach`` along the length L (continued along its
    tangent beyond the width limit, module docstring)."""
    if delta <= 0.0:
        return 0.0, 0.0
    c = h1 + h2
    Pw, dw, sw = _width_limit(L, R1, R2, h1, h2)
    if delta >= dw:
        return (Pw + (delta - dw) / sw) * L, L / sw
    dR = R2 - R1
    # A start from the equal-radius form with its logarithm frozen at a first guess.
    P = np.pi * delta / c / max(np.log(4.0 * np.pi * dR / (c * (np.pi * delta / c))) - 1.0, 1.0)
    P = min(P, Pw)
    for _ in range(60):
        d = bushing_approach(P, R1, R2, h1, h2)
        slope = d / P - c / np.pi  # dδ/dP > 0 below the width limit
        # Newton on ln P: δ changes by slope·P per unit of ln P.
        step = (delta - d) / (slope * P)
        step = min(max(step, -1.0), 1.0)
        P = min(P * np.exp(step), Pw)
        if abs(step) < 1e-14:
            break
    slope = bushing_approach(P, R1, R2, h1, h2) / P - c / np.pi
    return P * L, L / slope


@njit(cache=True, borrowed=True, error_model="numpy")
def bushing_deflection(F: float, L: float, R1: float, R2: float, h1: float, h2: float) -> float:
    """δ (m) under the force F (N) along L: ``bushing_approach``, continued along its tangent
    beyond the width limit (the inverse of ``bushing_force``)."""
    if F <= 0.0:
        return 0.0
    P = F / L
    Pw, dw, sw = _width_limit(L, R1, R2, h1, h2)
    if P >= Pw:
        return dw + (P - Pw) * sw
    return bushing_approach(P, R1, R2, h1, h2)
