"""The stick system of the hybrid friction model (model.md §6.2), shared by every model.

Interfaces in stick get their friction from the reduced equations: every constrained slip rate
is linear in the unknown friction forces and torques λ, with a symmetric positive definite
matrix A = J M⁻¹ Jᵀ. Only the stuck entries are unknown; the slipping ones are Coulomb values.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit

ZERO_SLIP = 1e-6  # a slip velocity below this (m/s, rad/s) is zero for choosing a direction


@njit(cache=True, error_model="numpy", inline="always")
def solve_stick(
    A: np.ndarray, b: np.ndarray, stuck: np.ndarray, lam: np.ndarray, n: int
) -> None:
    """Solve A_ss λ_s = b_s − A_sk λ_k for the stuck entries of λ (Gaussian elimination).

    ``A`` (n×n, SPD), ``b`` and ``lam`` (known entries set) are overwritten in place.
    """
    # Move the known (slipping) unknowns to the right-hand side.
    for i in range(n):
        if stuck[i] != 0.0:
            for j in range(n):
                if stuck[j] == 0.0:
                    b[i] -= A[i, j] * lam[j]
    # Forward elimination over the stuck sub-block.
    for k in range(n):
        if stuck[k] == 0.0:
            continue
        piv = A[k, k]
        for i in range(k + 1, n):
            if stuck[i] == 0.0:
                continue
            f = A[i, k] / piv
            for j in range(k, n):
                if stuck[j] != 0.0:
                    A[i, j] -= f * A[k, j]
            b[i] -= f * b[k]
    for k in range(n - 1, -1, -1):
        if stuck[k] == 0.0:
            continue
        s = b[k]
        for j in range(k + 1, n):
            if stuck[j] != 0.0:
                s -= A[k, j] * lam[j]
        lam[k] = s / A[k, k]
