"""Plausible ranges of a case's values, and the unit a value outside its range was likely meant in.

A bare number in a case file is SI: ``spin_speed_rad_s = 18000`` is 18 000 rad/s (172 000 rpm),
``radial_clearance_m = 0.25`` a quarter of a metre. Both validate (they are positive numbers) and
run. This module knows what a touchdown case looks like: each rule gives a key's plausible range,
in SI, from the machine's own other values where that is what bounds it (a clearance is a small
fraction of its journal's diameter), and for a value outside it the common unit slip that would
put it inside ("0.25 m — did you mean 0.25 mm?").

The ranges are wide on purpose: they catch unit slips (factors of 10³ or 2π/60), not unusual
machines. They are warnings; ``--strict`` (CLI) or ``strict=True`` makes them errors.

How the bounds were chosen: each is at least ten times wider than the values of the shipped
presets and of the machines in the AMB touchdown literature on either side, and each excludes
the value a unit slip of the preset's own value gives (mm read as m, rpm read as rad/s). The
eccentricity bound follows the balance grades of ISO 21940-11 (G = e·Ω in mm/s): G40, the
coarsest grade for rigid rotors of machines, is e = 0.4 mm at 100 rad/s.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from .config import Config

# Units a value in SI may have been written in by mistake: (name, SI per unit), by key suffix.
SLIPS: dict[str, tuple[tuple[str, float], ...]] = {
    "_m": (("mm", 1e-3), ("µm", 1e-6), ("cm", 1e-2)),
    "_rad_s": (("rpm", 2.0 * math.pi / 60.0), ("Hz", 2.0 * math.pi)),
    "_kg": (("g", 1e-3), ("t", 1e3)),
    "_kg_m2": (("kg mm²", 1e-6), ("kg cm²", 1e-4), ("g mm²", 1e-9), ("g cm²", 1e-7)),
    "_kg_m": (("g mm", 1e-6), ("kg mm", 1e-3), ("g cm", 1e-5)),
    "_m_s2": (("mm/s²", 1e-3),),
    "_s": (("ms", 1e-3),),
}


@dataclass(frozen=True)
class Implausible:
    """A value outside its plausible range: the key, the value as read (SI), the range, why,
    and the unit it was likely meant in (None when no slip explains it)."""

    key: str
    value: float
    unit: str
    low: float
    high: float
    why: str
    meant: str | None
    shown: str = ""  # the key as messages show it (its schema-1 name beside it)

    def message(self) -> str:
        hint = f" — did you mean {self.value:g} {self.meant}?" if self.meant else ""
        return (f"{self.shown or self.key} = {self.value:g} {self.unit} is implausible{hint} (plausible: "
                f"{self.low:.3g}–{self.high:.3g} {self.unit}: {self.why})")


@dataclass(frozen=True)
class Rule:
    """A key's plausible range; ``*`` in the key: every station, by its name."""

    key: str
    unit: str
    bounds: Callable[[Config], tuple[float, float]]
    why: str
    magnitude: bool = False  # the range bounds |value| (a signed height)


def _r(cfg: Config) -> float:
    return 0.5 * cfg.machine.rotor.journal_diameter_m


def _m(cfg: Config) -> float:
    return cfg.machine.rotor.mass_kg


def _reach(cfg: Config) -> float:
    return max(abs(s.height_m) for s in cfg.machine.stations)


_ST = "machine.stations.*."
RULES: tuple[Rule, ...] = (
    Rule("machine.rotor.mass_kg", "kg", lambda c: (0.05, 1e5), "rotors from 50 g to 100 t"),
    Rule("machine.rotor.journal_diameter_m", "m", lambda c: (2e-3, 2.0),
         "journals from 2 mm to 2 m"),
    Rule(_ST + "height_m", "m", lambda c: (2e-3, 10.0),
         "centre of mass to AB plane, 2 mm to 10 m", magnitude=True),
    Rule("machine.rotor.polar_inertia_kg_m2", "kg m2",
         lambda c: (_m(c) * (0.2 * _r(c)) ** 2, _m(c) * (60.0 * _r(c)) ** 2),
         "radius of gyration between 0.2 and 60 journal radii"),
    Rule("machine.rotor.transverse_inertia_kg_m2", "kg m2",
         lambda c: (_m(c) * (0.2 * _r(c)) ** 2, _m(c) * (4.0 * max(_reach(c), _r(c))) ** 2),
         "radius of gyration between 0.2 journal radii and 4 bearing distances"),
    Rule("machine.rotor.unbalance_kg_m", "kg m", lambda c: (0.0, 1e-3 * _m(c)),
         "mass eccentricity U/m up to 1 mm"),
    Rule(_ST + "radial_clearance_m", "m",
         lambda c: (4e-5 * _r(c), 0.1 * _r(c)),
         "clearance 0.002 %–5 % of the journal diameter"),
    Rule("machine.axial.gap_m", "m", lambda c: (1e-6, 0.05), "axial gap 1 µm to 50 mm"),
    Rule("initial_state.spin_speed_rad_s", "rad/s",
         lambda c: (0.1, min(1.5e4, 600.0 / _r(c))),
         "spin 1 rpm to 143 000 rpm, journal surface below 600 m/s"),
    Rule("initial_state.inner_ring_speed_rad_s", "rad/s",
         lambda c: (-2.0 * c.initial_state.spin_speed_rad_s,
                    2.0 * c.initial_state.spin_speed_rad_s), "at most twice the spin"),
    Rule(_ST + "bearing.friction_torque_coefficient", "1", lambda c: (0.0, 20.0),
         "c_Tf from 0 to 20 times the running torque"),
    Rule(_ST + "bearing.ring_inertia_kg_m2", "kg m2",
         lambda c: (1e-9, 0.05 * c.machine.rotor.polar_inertia_kg_m2 + 1e-3),
         "the inner ring (with balls and cage) far lighter than the rotor"),
    Rule(_ST + "friction_coefficient", "1", lambda c: (0.0, 1.0), "dry friction 0–1"),
    Rule(_ST + "bearing.bushing.hardness_Pa", "Pa", lambda c: (2e7, 3e10),
         "hardness from a soft polymer (20 MPa) to a ceramic (30 GPa)"),
    Rule(_ST + "bearing.bushing.wear_coefficient", "1", lambda c: (1e-9, 0.1),
         "Archard's K of dry pairs, 1e-9 (polymer on steel) to 0.1 (severe adhesive wear)"),
    Rule(_ST + "bearing.bushing.length_m", "m", lambda c: (0.05 * _r(c), 10.0 * _r(c)),
         "bushing length 0.025 to 5 journal diameters"),
    Rule("machine.gravity_m_s2", "m/s2", lambda c: (0.0, 30.0), "up to three g"),
)


def _keys(cfg: Config, key: str) -> list[str]:
    if "*" not in key:
        return [key]
    return [key.replace("*", s.name) for s in cfg.machine.stations]


def _slip(key: str, value: float, low: float, high: float) -> str | None:
    for suffix, slips in sorted(SLIPS.items(), key=lambda kv: -len(kv[0])):
        if key.endswith(suffix):
            for name, factor in slips:
                if low <= value * factor <= high:
                    return name
            return None
    return None


def implausible_values(cfg: Config) -> list[Implausible]:
    """Every value of ``cfg`` outside its plausible range, in rule order; each names the key as
    ``rotordrop.config_v1.shown_key`` does (its schema-1 name beside it)."""
    from .config import get_dotted
    from .config_v1 import shown_key

    data = cfg.model_dump(mode="python")
    out = []
    for rule in RULES:
        lo, hi = rule.bounds(cfg)
        for key in _keys(cfg, rule.key):
            try:
                v = get_dotted(data, key)
            except KeyError:  # inside a value a later station leaves to the first's
                continue
            if v is None:  # unset: a later station's repeats the first's, checked there
                continue
            v = float(v)
            if lo <= (abs(v) if rule.magnitude else v) <= hi:
                continue
            slip = _slip(key, abs(v) if rule.magnitude else v, lo, hi)
            out.append(Implausible(key, v, rule.unit, lo, hi, rule.why, slip, shown_key(cfg, key)))
    return out
