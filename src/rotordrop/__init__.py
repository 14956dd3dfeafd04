"""rotordrop: touchdown of an AMB rotor on its auxiliary ball bearing.

The public names are imported on first use (PEP 562), so that ``rotordrop --help`` and the
light commands start without loading numba, scipy or xarray.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._lazy import lazy_exports
from ._version import __version__ as __version__

_EXPORTS = {
    "BallBearing": ".bearing", "BearingPair": ".bearing", "ConfigError": ".casefile",
    "load_config": ".cases", "Config": ".config", "implausible_values": ".plausibility",
    "load_preset": ".presets", "load_result": ".runfile", "save_result": ".runfile",
    "Result": ".touchdown", "simulate": ".api",
}

__all__ = [
    "BallBearing", "BearingPair", "Config", "ConfigError", "Result", "__version__",
    "implausible_values", "load_config", "load_preset", "load_result", "save_result", "simulate",
]

if TYPE_CHECKING:
    from .api import simulate
    from .bearing import BallBearing, BearingPair
    from .casefile import ConfigError
    from .cases import load_config
    from .config import Config
    from .plausibility import implausible_values
    from .presets import load_preset
    from .runfile import load_result, save_result
    from .touchdown import Result


__getattr__ = lazy_exports(__name__, globals(), _EXPORTS)


def __dir__() -> list[str]:
    return sorted(__all__)
