"""Copies between the kernels' arrays by element.

Numba's slice assignment of one array into another may allocate a temporary copy (for a source
that overlaps its target), which needs its reference counting: the borrowed kernels
(``_jit.njit``) copy with these instead.
"""

from __future__ import annotations

import numpy as np

from .._jit import njit


@njit(cache=True, error_model="numpy", borrowed=True, inline="always")
def copy_into(dst: np.ndarray, src: np.ndarray) -> None:
    """dst[i] = src[i] for every i of ``dst`` (1-D)."""
    for i in range(dst.size):
        dst[i] = src[i]


@njit(cache=True, error_model="numpy", borrowed=True, inline="always")
def copy_rows_into(dst: np.ndarray, src: np.ndarray) -> None:
    """dst[k, i] = src[k, i] for every element of ``dst`` (2-D)."""
    for k in range(dst.shape[0]):
        for i in range(dst.shape[1]):
            dst[k, i] = src[k, i]
