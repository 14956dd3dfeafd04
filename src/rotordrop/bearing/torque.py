"""Palmgren's empirical ring friction torque T = M0 + M1 (the paper's refs [24, 25]).

Palmgren (1959), *Ball and Roller Bearing Engineering*; Harris & Kotzalas (2007), chapter
"Friction in rolling bearings"; model.md §7.1. The formula is stated in customary units (N mm,
mm, r/min, mm²/s); the conversion happens here and nowhere else, so callers use SI only.
"""

from __future__ import annotations

import numpy as np

from .._jit import njit
from .layout import R_C0, R_DM, R_F0, R_FY, R_FZ, R_NU, R_P1_MODE, R_X0, R_Y0

RAD_S_TO_RPM = 30.0 / np.pi


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def power(x: float, y: float) -> float:
    """x^y: for finite x > 0 as exp(y ln x), which glibc computes in a fifth less time than pow
    or cbrt (its error grows as |y ln x| ulp: within 24 ulp of pow over the torque's ranges,
    tested); anything else (0, a negative, inf, NaN) as pow does, so a non-finite value shows."""
    if 0.0 < x < np.inf:
        return np.exp(y * np.log(x))
    return x**y


@njit(cache=True, borrowed=True, error_model="numpy")
def viscous_torque_Nm(speed_rad_s: float, p: np.ndarray, off: int) -> float:
    """M0 = 1e-7 f0 (ν n)^(2/3) d_m³ for ν n ≥ 2000, else 160e-7 f0 d_m³ (N mm → N m).

    The two branches are joined as max((ν n)^(2/3), 160): it equals Palmgren's split except for
    2000 ≤ ν n < 2024, and it keeps the torque continuous in speed, which the integrator's
    error control needs.
    """
    nu_n = p[off + R_NU] * abs(speed_rad_s) * RAD_S_TO_RPM
    dm_mm = p[off + R_DM] * 1e3
    return 1e-10 * p[off + R_F0] * max(power(nu_n, 2.0 / 3.0), 160.0) * dm_mm * dm_mm * dm_mm


@njit(cache=True, borrowed=True, error_model="numpy")
def load_torque_Nm(Fr_N: float, Fa_N: float, p: np.ndarray, off: int) -> float:
    """M1 = f1 P1 d_m with f1 = z (P0/C0)^y (Palmgren; Harris & Kotzalas 2007).

    P0 = max(X0 F_r + Y0 F_a, F_r) is the ISO 76 static equivalent load. P1 is
    max(F_a − 0.1 F_r, F_r) for angular-contact rows and max(3 F_a − 0.1 F_r, F_r) for
    deep-groove rows (SKF form), per model.md §7.1.
    """
    Fr = max(Fr_N, 0.0)
    Fa = max(Fa_N, 0.0)
    if Fr == 0.0 and Fa == 0.0:
        return 0.0
    P0 = max(p[off + R_X0] * Fr + p[off + R_Y0] * Fa, Fr)
    if p[off + R_P1_MODE] == 1.0:
        P1 = max(3.0 * Fa - 0.1 * Fr, Fr)
    else:
        P1 = max(Fa - 0.1 * Fr, Fr)
    # times 1/C0, not over C0: the reciprocal of a constant is ready long before P0, so the
    # right-hand side's longest chain (loads, then this, then pow) holds one division fewer
    f1 = p[off + R_FZ] * power(P0 * (1.0 / p[off + R_C0]), p[off + R_FY])
    return 1e-3 * f1 * P1 * p[off + R_DM] * 1e3


@njit(cache=True, borrowed=True, error_model="numpy")
def row_friction_torque_Nm(
    speed_rad_s: float, Fr_N: float, Fa_N: float, p: np.ndarray, off: int
) -> float:
    """T = M0 + M1 of one row in N m, before the paper's factor c_Tf (model.md Eq. 7.1)."""
    return viscous_torque_Nm(speed_rad_s, p, off) + load_torque_Nm(Fr_N, Fa_N, p, off)
