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
    """dst[i] = src[i] for every i of ``dst`` (1-D); ``src`` may not be shorter (no bounds are
    checked in compiled code: a short source would be read past its end)."""
    if src.size < dst.size:
        raise ValueError("copy_into: the source is shorter than the target")
    for i in range(dst.size):
        dst[i] = src[i]


@njit(cache=True, error_model="numpy", borrowed=True, inline="always")
def copy_rows_into(dst: np.ndarray, src: np.ndarray) -> None:
    """dst[k, i] = src[k, i] for every element of ``dst`` (2-D); ``src`` may not be smaller."""
    if src.shape[0] < dst.shape[0] or src.shape[1] < dst.shape[1]:
        raise ValueError("copy_rows_into: the source is smaller than the target")
    for k in range(dst.shape[0]):
        for i in range(dst.shape[1]):
            dst[k, i] = src[k, i]
