"""Dotted keys of either schema on a validated case: which schema a key belongs to, what it
names, and a new case with keys replaced (``Config.with_overrides``). A schema-1 key means what
it meant before schema 2: translated to its schema-2 key where it has one, else applied to the
case's schema-1 form (:func:`rotordrop.config_v1.downgrade`).
"""

from __future__ import annotations

from typing import Any

from .casefile import ConfigError, _validate, apply_overrides, key_exists
from .config import SCHEMA_VERSION, Config
from .config_v1 import SCHEMA_VERSION_1, V1_STATION_NAMES, ConfigV1, downgrade, upgrade


def schema_of_key(key: str) -> int:
    """The schema a dotted key belongs to: 2 when schema 2 has it (the shared sections too),
    1 when only schema 1 does (``friction.coefficient``), 2 for an unknown key whose first part
    is not schema 1's (its message then lists schema 2's keys)."""
    if key_exists(key, Config):
        return SCHEMA_VERSION
    if key_exists(key, ConfigV1) or key.split(".")[0] in set(ConfigV1.model_fields) - set(
            Config.model_fields):
        return SCHEMA_VERSION_1
    return SCHEMA_VERSION


def _split(overrides: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    v1 = {k: v for k, v in overrides.items() if schema_of_key(k) == SCHEMA_VERSION_1}
    return v1, {k: v for k, v in overrides.items() if k not in v1}


def _upgraded(c1: ConfigV1, names: tuple[str, ...] = V1_STATION_NAMES) -> dict[str, Any]:
    """``upgrade`` with the stations named ``names`` (a schema-2 case keeps its names when a
    schema-1 key is applied to it)."""
    data = upgrade(c1)
    m = data["machine"]
    rename = dict(zip(V1_STATION_NAMES, names, strict=False))
    for st in m["stations"]:
        st["name"] = rename.get(st["name"], st["name"])
    if m["axial"]["station"] is not None:
        m["axial"]["station"] = rename.get(m["axial"]["station"], m["axial"]["station"])
    return data


# Schema-1 keys that change what the case is made of (its model, its number of stations):
# applied to the case's schema-1 form, never translated.
STRUCTURAL = ("model", "lower_bearing.enabled")


def _translated(cfg: Config, data: dict[str, Any], key: str, value: Any) -> tuple[str, Any] | None:
    """The schema-2 key and value that a schema-1 key sets in ``cfg`` (its dump ``data``), or
    None where the key has no place there (a lower-AB key of a one-station case, a model-B
    rotor key under model A, a structural or unknown key): the case's schema-1 form takes it.

    A later station's unset value repeats the first station's in both schemas, so a key of the
    upper AB set on the first station means what it meant in schema 1."""
    from .config import get_dotted
    from .config_v1 import v2_key
    from .units import to_si

    names = tuple(s.name for s in cfg.machine.stations)
    lower = key.startswith("lower_bearing.") or key in ("rotor.lower_bearing_distance_m",
                                                        "geometry.axial_bearing")
    if key in STRUCTURAL or (lower and len(names) < 2 and value != "upper"):
        return None
    k2 = v2_key(key, names)
    if k2 is None or k2 == key:
        return None
    try:
        get_dotted(data, k2)
    except KeyError:
        return None
    if key == "rotor.lower_bearing_distance_m":  # schema 1: l_l below G; schema 2: signed
        value = to_si(key, value)
        value = -value if isinstance(value, int | float) and not isinstance(value, bool) else value
    elif key == "geometry.axial_bearing":
        value = {"upper": None, "lower": names[-1]}.get(value, value)
    return k2, value


def apply_case_overrides(cfg: Config, overrides: dict[str, Any]) -> Config:
    """A new validated case with dotted keys replaced, schema-1 keys first, then schema-2 keys.
    A schema-1 key is translated to its schema-2 key (``friction.coefficient`` sets the first
    station's μ, which a later station with its μ unset repeats); one that changes the model
    or the number of stations, or has no place in this case, is applied to the case's schema-1
    form, which a case of more than two stations does not have (a ConfigError says so).
    Problems name the keys as given."""
    v1, v2 = _split(overrides)
    data = cfg.model_dump(mode="python")
    moved: dict[str, Any] = {}
    back: dict[str, str] = {}  # schema-2 key → the schema-1 key it was given as
    for k, v in list(v1.items()):
        if (t := _translated(cfg, data, k, v)) is not None:
            moved[t[0]] = t[1]
            back[t[0]] = k
            del v1[k]
    if v1:
        d1 = downgrade(cfg)
        if d1 is None:
            raise ConfigError([(k, v, f"a schema-1 key; this case has {len(cfg.machine.stations)} "
                                "stations, which schema 1 cannot describe: use the schema-2 key "
                                "(machine.stations.NAME.…)") for k, v in v1.items()])
        if problems := apply_overrides(d1, v1, ConfigV1):
            raise ConfigError(problems)
        names = tuple(s.name for s in cfg.machine.stations)
        cfg = _validate(Config, _upgraded(_validate(ConfigV1, d1), names))
        data = cfg.model_dump(mode="python")
    if moved or v2:
        try:
            if problems := apply_overrides(data, {**moved, **v2}, Config):
                raise ConfigError(problems)
            cfg = _validate(Config, data)
        except ConfigError as exc:
            raise ConfigError([(_given(key, back), value, what)
                               for key, value, what in exc.problems]) from None
    return cfg


def _given(key: str, back: dict[str, str]) -> str:
    """A problem's key as the user gave it (a schema-1 key that was translated)."""
    for k2, k1 in back.items():
        if key == k2 or key.startswith(k2 + "."):
            return k1 + key[len(k2):]
    return key


def schema2_key(cfg: Config, key: str) -> str:
    """The schema-2 key that a key of either schema names in ``cfg``."""
    from .config_v1 import v2_key

    if schema_of_key(key) == SCHEMA_VERSION_1:
        return v2_key(key, tuple(s.name for s in cfg.machine.stations)) or key
    return key


def config_value(cfg: Config, key: str) -> Any:
    """The value at a dotted key of either schema (KeyError naming it where there is none)."""
    from .config import get_dotted

    if schema_of_key(key) == SCHEMA_VERSION_1:
        d1 = downgrade(cfg)
        if d1 is None:
            raise KeyError(f"{key!r} is a schema-1 key, and this case has no schema-1 form")
        return get_dotted(d1, key)
    return get_dotted(cfg.model_dump(mode="python"), key)
