"""The stick system of the hybrid friction model (model.md §6.2), shared by every model.

Interfaces in stick get their friction from the reduced equations: every constrained slip rate
is linear in the unknown friction forces and torques λ, with a symmetric positive definite
matrix A = J M⁻¹ Jᵀ. Only the stuck entries are unknown; the slipping ones are Coulomb values.
"""

from __future__ import annotations

import numpy as np

from ..._jit import njit

ZERO_SLIP = 1e-6  # a slip velocity below this (m/s, rad/s) is zero for choosing a direction


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def solve_stick(w: np.ndarray, ia: int, ib: int, il: int, i_stuck: int, n: int) -> None:
    """Solve A_ss λ_s = b_s − A_sk λ_k for the stuck entries of λ (Gaussian elimination).

    The system lies in the flat array ``w``: A (n×n, SPD, row-major) from ``ia``, b from
    ``ib``, λ (known entries set) from ``il`` and the stuck flags from ``i_stuck``; A, b and λ
    are overwritten in place. Offsets, not views: a view of ``w`` costs two atomic reference
    counts per evaluation, which was most of a right-hand side's time.
    """
    # Move the known (slipping) unknowns to the right-hand side.
    for i in range(n):
        if w[i_stuck + i] != 0.0:
            for j in range(n):
                if w[i_stuck + j] == 0.0:
                    w[ib + i] -= w[ia + i * n + j] * w[il + j]
    # Forward elimination over the stuck sub-block.
    for k in range(n):
        if w[i_stuck + k] == 0.0:
            continue
        piv = w[ia + k * n + k]
        for i in range(k + 1, n):
            if w[i_stuck + i] == 0.0:
                continue
            f = w[ia + i * n + k] / piv
            for j in range(k, n):
                if w[i_stuck + j] != 0.0:
                    w[ia + i * n + j] -= f * w[ia + k * n + j]
            w[ib + i] -= f * w[ib + k]
    for k in range(n - 1, -1, -1):
        if w[i_stuck + k] == 0.0:
            continue
        s = w[ib + k]
        for j in range(k + 1, n):
            if w[i_stuck + j] != 0.0:
                s -= w[ia + k * n + j] * w[il + j]
        w[il + k] = s / w[ia + k * n + k]
