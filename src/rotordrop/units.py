"""Units at the boundary: strings such as ``"0.19 mm"`` or ``"5000 rpm"`` become SI floats once.

Inside rotordrop every value is an SI float whose unit is spelled in its name
(``radial_clearance_m``). Case files and ``--set`` may give a quantity with units instead; the
field name's suffix says which SI unit the value must convert to, and pint checks the dimension.
"""

from __future__ import annotations

import math
from functools import lru_cache
from typing import Any

# Longest suffix first: "_kg_m2" must win over "_m2", "_m_s2" over "_s2", "_rad_s" over "_s".
UNIT_SUFFIXES: tuple[tuple[str, str, str], ...] = (
    ("_mm2_s", "mm**2/s", "a kinematic viscosity"),
    ("_kg_m2", "kg*m**2", "a moment of inertia"),
    ("_kg_m", "kg*m", "an unbalance (mass times radius)"),
    ("_m_s2", "m/s**2", "an acceleration"),
    ("_rad_s", "rad/s", "an angular speed"),
    ("_m_s", "m/s", "a speed"),
    ("_rad", "rad", "an angle"),
    ("_Pa", "Pa", "a pressure or modulus"),
    ("_hz", "Hz", "a frequency"),
    ("_kg", "kg", "a mass"),
    ("_N", "N", "a force"),
    ("_m", "m", "a length"),
    ("_s", "s", "a time"),
)


class UnitError(ValueError):
    """A value with units that cannot be converted to the unit its key names."""

    def __init__(self, key: str, value: Any, message: str) -> None:
        self.key = key
        self.value = value
        super().__init__(f"{key} = {value!r}: {message}")


@lru_cache(maxsize=1)
def registry():
    import pint

    return pint.UnitRegistry()


def si_unit_of(key: str) -> tuple[str, str] | None:
    """(pint unit, description) that the last part of a dotted key asks for, or None."""
    name = key.rsplit(".", 1)[-1]
    for suffix, unit, what in UNIT_SUFFIXES:
        if name.endswith(suffix):
            return unit, what
    return None


def to_si(key: str, value: Any) -> Any:
    """Convert ``value`` for ``key`` to the key's SI unit when it is a string with units.

    Numbers pass through unchanged (they are SI already); strings for keys without a unit
    suffix (choices such as ``arrangement = "single"``) pass through for the model to check.
    """
    if not isinstance(value, str):
        return value
    unit = si_unit_of(key)
    if unit is None:
        return value
    target, what = unit
    ureg = registry()
    import pint

    try:
        q = ureg.Quantity(value.strip())
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError) as exc:
        raise UnitError(key, value, f"not a quantity ({exc}); give {what} such as "
                        f"'1.5 {target}'") from None
    if not isinstance(q, ureg.Quantity):
        raise UnitError(key, value, f"not a quantity; give {what} in {target}")
    if q.dimensionless and target != "rad":
        raise UnitError(key, value, f"has no unit; give {what} with its unit (e.g. "
                        f"'{q.magnitude} {target}') or a plain number in SI ({target})")
    try:
        si = float(q.to(target).magnitude)
    except pint.errors.DimensionalityError:
        raise UnitError(key, value, f"has dimension {q.dimensionality}, but {key.rsplit('.', 1)[-1]} "
                        f"is {what} ({ureg.Unit(target).dimensionality}, SI unit {target})") from None
    if not math.isfinite(si):
        raise UnitError(key, value, "must be finite")
    return si


def convert_tree(data: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    """A copy of a nested case dict with every string quantity converted to SI."""
    out: dict[str, Any] = {}
    for k, v in data.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out[k] = convert_tree(v, key + ".")
        else:
            out[k] = to_si(key, v)
    return out
