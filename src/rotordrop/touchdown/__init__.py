"""The touchdown simulator: the touchdown models' kernels and the production driver.

``Result`` and ``run_touchdown`` are imported on first use, so that the light parts of this package
(the layouts, the case checks of :mod:`.pack`) load without numba or xarray.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from .._lazy import lazy_exports

__all__ = ["Result", "run_touchdown"]

if TYPE_CHECKING:
    from .driver import run_touchdown
    from .result import Result

_EXPORTS = {"Result": ".result", "run_touchdown": ".driver"}


__getattr__ = lazy_exports(__name__, globals(), _EXPORTS)
