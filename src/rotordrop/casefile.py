"""Case files (TOML): reading and writing them, dotted overrides, and the problems of a case as
(key, value, allowed). Assembling a case (preset → file → ``--set`` → Python overrides) and the
checks that need its model are :mod:`rotordrop.cases`.

A case file names the preset it starts from and then sets any field of the parameter models
by its Python name, in SI or as a string with units. Every problem is reported before any
compute starts, each naming the dotted key, the value given and what is allowed.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from .config import Config, set_dotted
from .units import UnitError, si_unit_of, to_si

_MISSING = object()


class ConfigError(ValueError):
    """One or more invalid case values; ``problems`` is a list of (key, value, allowed)."""

    def __init__(self, problems: list[tuple[str, Any, str]]) -> None:
        self.problems = problems
        lines = []
        for key, value, what in problems[:MAX_SHOWN_PROBLEMS]:
            shown = "" if value is _MISSING else f" = {_short(repr(value))}"
            lines.append(f"{_short(key, 120)}{shown}: {what}")
        if len(problems) > MAX_SHOWN_PROBLEMS:
            lines.append(f"… and {len(problems) - MAX_SHOWN_PROBLEMS} more problems "
                         f"({len(problems)} in all)")
        super().__init__("; ".join(lines) if len(lines) == 1 else
                         "invalid case:\n  " + "\n  ".join(lines))


# A message names the first problems and counts the rest: a case with a million bad keys must
# not print a million lines.
MAX_SHOWN_PROBLEMS = 20


def _short(text: str, limit: int = 200) -> str:
    return text if len(text) <= limit else text[: limit - 1] + "…"


def _model_at(loc: tuple[Any, ...], root: type[BaseModel] = Config) -> type[BaseModel] | None:
    """The pydantic model class that the location (without the last part) points into."""
    model: type[BaseModel] = root
    for part in loc:
        field = model.model_fields.get(str(part))
        if field is None:
            return None
        ann = field.annotation
        candidates = [ann, *getattr(ann, "__args__", ())]
        nxt = next((c for c in candidates if isinstance(c, type) and issubclass(c, BaseModel)), None)
        if nxt is None:
            return None
        model = nxt
    return model


_BOUNDS = {"greater_than": ">", "greater_than_equal": ">=", "less_than": "<",
           "less_than_equal": "<="}


def _limit_text(name: str, ctx: dict[str, Any]) -> str:
    limit = next(iter(ctx.values()))
    unit = si_unit_of(name)
    text = f"{limit:.6g}" if isinstance(limit, float) else str(limit)
    if unit is not None:
        text += f" {unit[0]}"
        if unit[0] == "rad":
            text += f" ({math.degrees(float(limit)):.6g} deg)"
    return text


def unknown_key_text(name: str, allowed: list[str]) -> str:
    """"unknown key", the closest allowed key if one is close ("did you mean …"), and the
    allowed keys."""
    import difflib

    close = difflib.get_close_matches(name, allowed, n=1, cutoff=0.6)
    text = "unknown key" + (f"; did you mean {close[0]!r}?" if close else "")
    return text + (f" (allowed here: {', '.join(allowed)})" if allowed else "")


def problems_from_validation(exc: ValidationError, prefix: str = "",
                             root: type[BaseModel] = Config) -> list[tuple[str, Any, str]]:
    """Rewrite pydantic's errors as (dotted key, value, what is allowed); ``root`` is the model
    the locations start from."""
    out = []
    for err in exc.errors(include_url=False):
        loc = tuple(str(p) for p in err["loc"])
        key = prefix + ".".join(loc) if loc else prefix.rstrip(".") or "(case)"
        value = err.get("input", _MISSING)
        kind = err["type"]
        msg = err["msg"]
        if kind == "extra_forbidden":
            parent = _model_at(loc[:-1], root)
            allowed = sorted(parent.model_fields) if parent is not None else []
            msg = unknown_key_text(loc[-1] if loc else "", allowed)
        elif kind == "missing":
            msg = "required, not given (set it, or start from a preset)"
            value = _MISSING
        elif kind in _BOUNDS:
            msg = f"must be {_BOUNDS[kind]} {_limit_text(loc[-1] if loc else '', err['ctx'])}"
        elif kind in ("finite_number",):
            msg = "must be a finite number (NaN and infinity are not allowed)"
        elif kind == "value_error":
            msg = msg.removeprefix("Value error, ")
            if isinstance(value, dict):
                value = _MISSING
        elif isinstance(value, dict):
            value = _MISSING
        out.append((key, value, msg))
    return out


def read_case_file(path: str | Path) -> dict[str, Any]:
    """The raw TOML content of a case file (ConfigError naming the file when unreadable)."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError([(str(p), _MISSING, f"cannot read the case file ({exc.__class__.__name__}: "
                            f"{getattr(exc, 'strerror', None) or exc})")]) from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError([(str(p), _MISSING, f"not valid TOML ({exc})")]) from None
    except RecursionError:
        raise ConfigError([(str(p), _MISSING, "nested too deeply to be a case file (arrays or "
                            f"tables more than {MAX_DEPTH} levels deep)")]) from None
    if _depth(data) > MAX_DEPTH:
        raise ConfigError([(str(p), _MISSING, f"nested too deeply to be a case file (more than "
                            f"{MAX_DEPTH} levels of tables or arrays; a case has at most 4)")])
    return data


# A case nests at most four levels (auxiliary_bearing.row.key, force windows); anything much
# deeper is not a case, and refusing it early keeps every later walk of the tree bounded.
MAX_DEPTH = 16


def _depth(value: Any, level: int = 0) -> int:
    if level > MAX_DEPTH:
        return level
    if isinstance(value, dict):
        return max((_depth(v, level + 1) for v in value.values()), default=level + 1)
    if isinstance(value, list):
        return max((_depth(v, level + 1) for v in value), default=level + 1)
    return level


def _deep_merge(base: dict[str, Any], top: dict[str, Any]) -> dict[str, Any]:
    out = dict(base)
    for k, v in top.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = _deep_merge(out[k], v)
        else:
            out[k] = v
    return out


def unknown_dotted_key_text(key: str) -> str:
    """The unknown-key text for a dotted key, at the first part that does not exist."""
    parts = key.split(".")
    model: type[BaseModel] | None = Config
    for i, part in enumerate(parts):
        if model is None or part not in model.model_fields:
            allowed = sorted(model.model_fields) if model is not None else []
            where = ".".join(parts[: i + 1])
            text = unknown_key_text(part, allowed)
            return text if where == key else f"{where!r}: {text}"
        model = _model_at(tuple(parts[: i + 1]))
    return "unknown key"


def apply_overrides(data: dict[str, Any], overrides: dict[str, Any]) -> list[tuple[str, Any, str]]:
    """Set dotted keys in a case tree, values converted to SI (unit strings allowed); the
    problems (unknown key, bad unit) instead of an exception, so all are reported at once."""
    problems = []
    for key, value in overrides.items():
        try:
            set_dotted(data, key, to_si(key, value))
        except UnitError as exc:
            problems.append((exc.key, exc.value, str(exc).split(": ", 1)[1]))
        except KeyError:
            problems.append((key, value, unknown_dotted_key_text(key)))
    return problems


# Sections of a case file that describe a study of the case, read by their own commands
# (``rotordrop sweep``, ``rotordrop calibrate``); the case itself is the rest.
STUDY_SECTIONS = ("sweep", "calibrate")


def split_study_sections(data: dict[str, Any]) -> tuple[dict[str, Any], dict[str, Any]]:
    """(the case, its study sections) of a case file's content."""
    case = {k: v for k, v in data.items() if k not in STUDY_SECTIONS}
    return case, {k: data[k] for k in STUDY_SECTIONS if k in data}


def parse_set_option(item: str) -> tuple[str, Any]:
    """``KEY=VALUE`` from the command line: VALUE is read as a TOML value, else as a string."""
    if "=" not in item:
        raise ConfigError([(item, _MISSING, "--set expects KEY=VALUE (with '=', no spaces "
                            "around it unless quoted: --set rotor.mass_kg=35)")])
    key, raw = (s.strip() for s in item.split("=", 1))
    try:
        value = tomllib.loads(f"v = {raw}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw
    return key, value


# ---- writing ------------------------------------------------------------------------------
def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {type(v).__name__} to TOML")


def config_to_toml(cfg: Config) -> str:
    """The complete validated case as TOML (SI values; unset optional values as comments).

    ``load_config`` of this text gives back an equal ``Config``: floats are written with
    ``repr``, which round-trips exactly.
    """
    lines = [f"# rotordrop case, complete and validated (SI units); parameter set {cfg.parameter_set!r}"]

    def table(name: str, data: dict[str, Any]) -> None:
        scalars = {k: v for k, v in data.items() if not isinstance(v, dict)}
        subs = {k: v for k, v in data.items() if isinstance(v, dict)}
        if name:
            lines.append("")
            lines.append(f"[{name}]")
        for k, v in scalars.items():
            lines.append(f"# {k} not set (default)" if v is None else f"{k} = {_toml_value(v)}")
        for k, v in subs.items():
            table(f"{name}.{k}" if name else k, v)

    table("", cfg.model_dump(mode="python"))
    return "\n".join(lines) + "\n"
