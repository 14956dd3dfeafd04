"""Sjövall load integrals J_r(ε), J_a(ε) of a single-row ball bearing (and, with the exponent
10/9 of line contact, a cylindrical roller bearing's J_r: ``bearing.roller``).

Definitions (Sjövall 1933; Harris & Kotzalas 2007, combined radial and thrust load;
model.md Eq. 4.10; the paper's Okamoto Eqs. 10-12 and 10-13)::

    q(ψ) = [1 - (1 - cos ψ)/(2ε)]_+^(3/2)
    J_r(ε) = 1/(2π) ∫ q(ψ) cos ψ dψ,   J_a(ε) = 1/(2π) ∫ q(ψ) dψ   over the loaded zone.

The integrals are tabulated once, at import, on s = √(ε/(1+ε)) ∈ [0, 1]. In that variable
both ends are regular: J ≈ (3/8)·s for ε → 0 and J_r ≈ 3(1-s²)/(8s²) for ε → ∞, so linear
interpolation on 4001 nodes is accurate to about 1e-7 and, being linear, keeps the monotone
pieces of the table monotone.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import quad

from .._jit import njit

N_TABLE = 4001
_S_GRID = np.linspace(0.0, 1.0, N_TABLE)


POINT = 1.5  # the load–deflection exponent of point contact (balls); line contact's is 10/9


def _q(psi: np.ndarray | float, eps: float, n: float = POINT) -> np.ndarray | float:
    return np.maximum(1.0 - (1.0 - np.cos(psi)) / (2.0 * eps), 0.0) ** n


def sjovall_quad(eps: float, n: float = POINT) -> tuple[float, float]:
    """Reference J_r, J_a by adaptive quadrature (scipy.integrate.quad); slow, exact. ``n``:
    the contact's load–deflection exponent (3/2 balls, 10/9 rollers)."""
    if eps <= 0.0:
        return 0.0, 0.0
    if not np.isfinite(eps):
        return 0.0, 1.0
    psi_l = np.arccos(1.0 - 2.0 * eps) if eps <= 1.0 else np.pi
    jr = quad(lambda p: _q(p, eps, n) * np.cos(p), 0.0, psi_l, epsabs=1e-13, epsrel=1e-12,
              limit=200)[0]
    ja = quad(lambda p: _q(p, eps, n), 0.0, psi_l, epsabs=1e-13, epsrel=1e-12, limit=200)[0]
    return jr / np.pi, ja / np.pi


def table_nodes() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(ε at the table's nodes, φ and its Gauss weights, ψ): the quadrature rules of the
    tables. Partly loaded ring (ε < 1): sin(ψ/2) = √ε sin φ maps the loaded zone to
    φ ∈ [0, π/2] and turns q into cos^(2n)φ, smooth, for 400-point Gauss–Legendre. Fully loaded
    ring (ε > 1): q is smooth and 2π-periodic, where the trapezoidal rule on ψ converges
    geometrically."""
    u = _S_GRID**2
    with np.errstate(divide="ignore"):
        eps = u / (1.0 - u)
    x, w = np.polynomial.legendre.leggauss(400)
    phi = 0.25 * np.pi * (x + 1.0)
    wphi = 0.25 * np.pi * w
    psi = np.linspace(-np.pi, np.pi, 4096, endpoint=False)
    return eps, phi, wphi, psi


def _tabulate(n: float = POINT) -> tuple[np.ndarray, np.ndarray]:
    """J_r, J_a on the table's nodes for the exponent ``n`` (the balls' table, and the roller
    bearing's J_r with n = 10/9)."""
    eps, phi, wphi, psi = table_nodes()
    jr = np.zeros(N_TABLE)
    ja = np.zeros(N_TABLE)
    ja[-1] = 1.0  # ε = ∞: every ball carries Q_max
    for k in range(1, N_TABLE - 1):
        e = eps[k]
        if abs(e - 1.0) < 0.05:
            # Both fast rules lose accuracy where the loaded zone just closes; quad does not.
            jr[k], ja[k] = sjovall_quad(e, n)
        elif e < 1.0:
            sin2 = np.sin(phi) ** 2
            g = np.cos(phi) ** (2.0 * n + 1.0) / np.sqrt(1.0 - e * sin2) * 2.0 * np.sqrt(e) / np.pi
            ja[k] = np.dot(wphi, g)
            jr[k] = np.dot(wphi, g * (1.0 - 2.0 * e * sin2))
        else:
            qv = _q(psi, e, n)
            ja[k] = qv.mean()
            jr[k] = (qv * np.cos(psi)).mean()
    return jr, ja


_JR_TABLE, _JA_TABLE = _tabulate()


@njit(cache=True, borrowed=True, error_model="numpy")
def sjovall_from_u(u: float) -> tuple[float, float]:
    """J_r, J_a as functions of u = ε/(1+ε) ∈ [0, 1] (u = 1 is ε = ∞). Compiled, O(1)."""
    if u <= 0.0:
        return 0.0, 0.0
    if u >= 1.0:
        return 0.0, 1.0
    x = np.sqrt(u) * (N_TABLE - 1)
    i = int(x)
    if i >= N_TABLE - 1:
        i = N_TABLE - 2
    f = x - i
    jr = _JR_TABLE[i] + f * (_JR_TABLE[i + 1] - _JR_TABLE[i])
    ja = _JA_TABLE[i] + f * (_JA_TABLE[i + 1] - _JA_TABLE[i])
    return jr, ja


def sjovall_integrals(eps: float | np.ndarray) -> tuple[float | np.ndarray, float | np.ndarray]:
    """Sjövall integrals (J_r, J_a) for 0 ≤ ε ≤ ∞ (scalar or array); ε ≤ 0 gives (0, 0)."""
    e = np.asarray(eps, dtype=float)
    if np.any(np.isnan(e)):
        raise ValueError("eps must not be NaN")
    with np.errstate(invalid="ignore"):
        u = np.where(np.isinf(e), 1.0, np.where(e > 0.0, e / (1.0 + e), 0.0))
    jr = np.empty_like(u)
    ja = np.empty_like(u)
    for idx, ui in np.ndenumerate(u):
        jr[idx], ja[idx] = sjovall_from_u(float(ui))
    if jr.ndim == 0:
        return float(jr), float(ja)
    return jr, ja
