"""A cylindrical roller bearing's internal load model (line contact): the roller's
load–deflection law, the load distribution over the rollers with the bearing's internal
clearance, and the radial force a radial deflection gives.

* Roller load–deflection (Palmgren 1959, as given by Harris & Kotzalas 2007 for a steel
  roller on a steel raceway): one line contact of effective length l compresses by
  δ = 3.84e-5 Q^0.9 / l^0.8 (δ, l in mm, Q in N). A roller between the inner and the outer
  raceway is two such contacts in series, so Q = K_n δ^(10/9) with
  K_n = (l^0.8 / 7.68e-5)^(10/9) in N/mm^(10/9) (``roller_contact_constant``, in SI).
* Load distribution (Harris & Kotzalas 2007; the same construction as Sjövall's for balls,
  model.md §4): a radial deflection δ_r of the inner ring with the diametral clearance P_d
  compresses the roller at angle ψ from the load's line by δ_ψ = δ_r cos ψ − P_d/2, so
  Q_ψ = K_n δ_ψ^(10/9) where positive, and F_r = Σ_ψ Q_ψ cos ψ. With ε = ½ (1 − P_d/(2 δ_r))
  and δ_max = δ_r − P_d/2 this is F_r = Z K_n δ_max^(10/9) J_r(ε), the line-contact
  integral J_r(ε) = 1/(2π) ∫ [1 − (1 − cos ψ)/(2ε)]_+^(10/9) cos ψ dψ: its value at ε = ½
  (zero clearance) gives the Stribeck constant Q_max = F_r/(Z J_r) = 4.08 F_r/Z for line
  contact (NSK, CAT E728g §5.1, Eq. 5).

The integral is tabulated once, at import, as the ball bearing's (``sjovall``); the compiled
``roller_radial_force`` reads it in O(1). ``roller_loads`` is the discrete reference: every
roller's load at a given cage angle. The bearing itself (its inputs, ratings, torque, the
kernels' block) is ``roller_bearing.CylindricalRollerBearing``, which loads without numba.
"""

from __future__ import annotations

import numpy as np

from .._jit import njit
from .roller_bearing import LINE_EXPONENT
from .sjovall import N_TABLE, _q, sjovall_quad, table_nodes


def line_integral_quad(eps: float) -> float:
    """Reference J_r(ε) of line contact by adaptive quadrature (slow, exact)."""
    return sjovall_quad(eps, LINE_EXPONENT)[0]


def _tabulate_line() -> np.ndarray:
    """J_r of line contact on the balls' table nodes (``sjovall``), by the balls' rules
    vectorised over the nodes (8 times faster than their loop: this table is built in every
    process that loads the station's kernels, a ball run's too): a partly loaded ring through
    sin(ψ/2) = √ε sin φ, a fully loaded one by the periodic trapezoidal rule, ``sjovall_quad``
    where the loaded zone just closes."""
    eps, phi, wphi, psi = table_nodes()
    jr = np.zeros(N_TABLE)
    e = eps[1:-1]
    part, full = e < 0.95, e > 1.05
    sin2 = np.sin(phi) ** 2
    ep = e[part][:, None]
    g = (np.cos(phi) ** (2.0 * LINE_EXPONENT + 1.0) / np.sqrt(1.0 - ep * sin2)
         * 2.0 * np.sqrt(ep) / np.pi)
    out = np.zeros(e.size)
    out[part] = (g * (1.0 - 2.0 * ep * sin2)) @ wphi
    out[full] = (_q(psi[None, :], e[full][:, None], LINE_EXPONENT) * np.cos(psi)).mean(axis=1)
    for k in np.flatnonzero(~part & ~full):
        out[k] = line_integral_quad(float(e[k]))
    jr[1:-1] = out
    return jr


_JR_LINE = _tabulate_line()


@njit(cache=True, borrowed=True, error_model="numpy")
def line_jr_from_u(u: float) -> float:
    """J_r of line contact as a function of u = ε/(1+ε) ∈ [0, 1]. Compiled, O(1)."""
    if u <= 0.0 or u >= 1.0:
        return 0.0
    x = np.sqrt(u) * (N_TABLE - 1)
    i = int(x)
    if i >= N_TABLE - 2:
        i = N_TABLE - 2
    f = x - i
    return _JR_LINE[i] + f * (_JR_LINE[i + 1] - _JR_LINE[i])


@njit(cache=True, borrowed=True, error_model="numpy")
def roller_radial_force(dr: float, k_n: float, n_rollers: float, clearance_d: float
                        ) -> tuple[float, float]:
    """(F_r, Q_max) of a cylindrical roller bearing whose inner ring is deflected radially by
    ``dr`` (m) with diametral clearance P_d = ``clearance_d`` (m; module docstring)."""
    d_max = dr - 0.5 * clearance_d
    if d_max <= 0.0:
        return 0.0, 0.0
    # ε = ½ (1 − P_d/(2 δ_r)); u = ε/(1+ε), finite for every δ_r > P_d/2
    eps = 0.5 * (1.0 - 0.5 * clearance_d / dr)
    q_max = k_n * d_max ** LINE_EXPONENT
    return n_rollers * q_max * line_jr_from_u(eps / (1.0 + eps)), q_max


def roller_loads(dr: float, k_n: float, n_rollers: int, clearance_d: float,
                 cage_angle_rad: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """(ψ_j, Q_j): every roller's angle from the load's line and its load (N) for a radial
    deflection ``dr``, the first roller at ``cage_angle_rad``: the discrete distribution."""
    psi = cage_angle_rad + 2.0 * np.pi * np.arange(n_rollers) / n_rollers
    d = dr * np.cos(psi) - 0.5 * clearance_d
    return psi, k_n * np.where(d > 0.0, d, 0.0) ** LINE_EXPONENT


def radial_deflection(force_N: float, k_n: float, n_rollers: int, clearance_d: float,
                      cage_angle_rad: float = 0.0) -> float:
    """δ_r (m) at which the discrete rollers carry ``force_N`` along the load's line."""
    from scipy.optimize import brentq

    def residual(dr: float) -> float:
        psi, q = roller_loads(dr, k_n, n_rollers, clearance_d, cage_angle_rad)
        return float(np.sum(q * np.cos(psi))) - force_N

    hi = 0.5 * clearance_d + 1e-9
    while residual(hi) < 0.0:
        hi *= 2.0
    return brentq(residual, 0.5 * clearance_d, hi, xtol=1e-16, rtol=1e-14)

