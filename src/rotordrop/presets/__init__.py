"""Named parameter sets, each a module named after its source, with per-value provenance."""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the config (and the bearing model behind it) loads with the first preset
    from ..config import Config

_PRESETS = {"sun2021": "sun2021", "sun2021_b": "sun2021_b", "sun2021_calibrated": "sun2021_calibrated"}


@dataclass(frozen=True)
class Provenance:
    """Where a value comes from: ``paper``, ``literature``, ``assumption`` or ``derived``."""

    kind: str
    source: str
    note: str = ""


def available_presets() -> list[str]:
    return sorted(_PRESETS)


def _module(name: str):
    if name not in _PRESETS:
        raise KeyError(
            f"unknown preset {name!r}; available presets: {', '.join(available_presets())}"
        )
    return importlib.import_module(f"{__name__}.{_PRESETS[name]}")


def load_preset(name: str) -> Config:
    """The validated configuration of a named parameter set, e.g. ``load_preset("sun2021")``."""
    from ..config import Config

    return Config.model_validate(_module(name).parameters())


def preset_provenance(name: str) -> dict[str, Provenance]:
    """Dotted key → provenance of every value the preset sets."""
    return dict(_module(name).PROVENANCE)


def preset_citation(name: str) -> str:
    return _module(name).CITATION


def case_provenance(cfg: Config) -> dict[str, dict[str, str]]:
    """Dotted key → provenance of a case: its preset's, with values changed from the preset
    marked ``case``."""
    from ..config import flatten_dotted

    if cfg.parameter_set not in available_presets():
        return {}
    prov = {k: vars(v) for k, v in preset_provenance(cfg.parameter_set).items()}
    ref = dict(flatten_dotted(load_preset(cfg.parameter_set).model_dump(mode="json")))
    for key, value in flatten_dotted(cfg.model_dump(mode="json")):
        if key in ref and ref[key] != value:
            prov[key] = {"kind": "case", "source": "set in the case or an override",
                         "note": f"preset value {ref[key]!r}"}
    return prov


def parameter_rows(cfg, provenance: dict[str, dict[str, str]]) -> list[dict[str, str]]:
    """Key, value, SI unit and provenance of every field of a configuration."""
    from ..config import flatten_dotted
    from ..units import si_unit_of

    rows = []
    for key, value in flatten_dotted(cfg.model_dump(mode="json")):
        unit = si_unit_of(key)
        p = provenance.get(key, {})
        rows.append({
            "key": key,
            "value": "(not set)" if value is None else (f"{value:.6g}" if isinstance(value, float)
                                                       else str(value)),
            "unit": unit[0] if unit else "",
            "kind": p.get("kind", "default"),
            "source": "; ".join(x for x in (p.get("source", ""), p.get("note", "")) if x),
        })
    return rows
