"""Case files (TOML): reading and writing them, dotted overrides, and the problems of a case as
(key, value, allowed). Assembling a case (preset → file → ``--set`` → Python overrides) and the
checks that need its model are :mod:`rotordrop.cases`.

A case file names the preset it starts from and then sets any field of the parameter models
by its Python name, in SI or as a string with units. Every problem is reported before any
compute starts, each naming the dotted key, the value given and what is allowed.
"""

from __future__ import annotations

import math
import re
import tomllib
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ValidationError

from .config import (
    SCHEMA_VERSION,
    STATION_NAME_PATTERN,
    Config,
    flatten_dotted,
    get_dotted,
    set_dotted,
    with_pre_spin_frame_policy,
)
from .config_v1 import SCHEMA_VERSION_1, ConfigV1, upgrade
from .units import UnitError, convert_tree, si_unit_of, to_si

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


def _classes(ann: Any) -> tuple[list[type[BaseModel]], bool]:
    """The pydantic models an annotation holds (through Optional, unions and tuples), and
    whether it is a list of them (the next key part then names an item)."""
    found: list[type[BaseModel]] = []
    is_list = False

    def walk(a: Any) -> None:
        nonlocal is_list
        if isinstance(a, type) and issubclass(a, BaseModel):
            found.append(a)
            return
        if getattr(a, "__origin__", None) in (tuple, list):
            is_list = True
        for x in getattr(a, "__args__", ()):
            walk(x)

    walk(ann)
    return found, is_list


def _tag_of(model: type[BaseModel]) -> str | None:
    field = model.model_fields.get("model")
    args = getattr(field.annotation, "__args__", ()) if field is not None else ()
    return args[0] if len(args) == 1 and isinstance(args[0], str) else None


def _steps(loc: tuple[Any, ...], root: type[BaseModel]):
    """Walk a location through the schema ``root``, part by part: (part, kind, classes, item
    next), ``kind`` being "item" (the part names a list item: a station by name or index),
    "tag" (it names a union member by its tag: no key part of the user's) or "field";
    ``classes`` the pydantic models it may point into after the part (more than one inside a
    union until a tag names one); ``item next`` whether the next part names a list item."""
    models: list[type[BaseModel]] = [root]
    item_next = False
    for part in loc:
        if item_next:
            item_next = False
            yield part, "item", models, False
            continue
        if len(models) > 1 and (tagged := [m for m in models if _tag_of(m) == str(part)]):
            models = tagged
            yield part, "tag", models, False
            continue
        nxt: list[type[BaseModel]] = []
        for m in models:
            field = m.model_fields.get(str(part))
            if field is not None:
                found, is_list = _classes(field.annotation)
                nxt += [c for c in found if c not in nxt]
                item_next = item_next or is_list
        models = nxt
        yield part, "field", models, item_next


def _walk(loc: tuple[Any, ...], root: type[BaseModel]) -> tuple[list[type[BaseModel]], bool]:
    """The pydantic model classes that a location may point into, and whether the next part
    must name a list item."""
    step: tuple[Any, str, list[type[BaseModel]], bool] = (None, "field", [root], False)
    for step in _steps(loc, root):
        if step[1] == "field" and not step[2]:
            return [], False
    return step[2], step[3]


def _models_at(loc: tuple[Any, ...], root: type[BaseModel] = Config) -> list[type[BaseModel]]:
    models, item_next = _walk(loc, root)
    return [] if item_next else models


def _fields_at(loc: tuple[Any, ...], root: type[BaseModel]) -> list[str]:
    names: list[str] = []
    for m in _models_at(loc, root):
        names += [n for n in m.model_fields if n not in names]
    return sorted(names)


def key_exists(key: str, root: type[BaseModel] = Config) -> bool:
    """Whether a dotted key names a field of the schema ``root`` (a list part: any item)."""
    parts = key.split(".")
    return parts[-1] in _fields_at(tuple(parts[:-1]), root)


def _user_loc(loc: tuple[Any, ...], root: type[BaseModel], data: Any) -> list[str]:
    """A pydantic error location as the user's dotted key: a union's tag left out, a list item
    named by its ``name`` where the data gives one."""
    out: list[str] = []
    node = data
    for part, kind, _, _ in _steps(loc, root):
        if kind == "tag":
            continue
        if kind == "item":
            item = node[part] if isinstance(node, (list, tuple)) and isinstance(part, int) and (
                part < len(node)) else None
            name = item.get("name") if isinstance(item, dict) else None
            # by its name where that is one (a bad name is the error: then by its index)
            good = isinstance(name, str) and re.fullmatch(STATION_NAME_PATTERN, name)
            out.append(name if good else str(part))
            node = item
        else:
            out.append(str(part))
            node = node.get(part) if isinstance(node, dict) else None
    return out


_SUBKEY = re.compile(
    r"^((?:stations|axial|gravity_direction)(?:\.[A-Za-z0-9_*]+)*)(?: = (.+?))?: (.*)$", re.S)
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
                             root: type[BaseModel] = Config,
                             data: Any = None) -> list[tuple[str, Any, str]]:
    """Rewrite pydantic's errors as (dotted key, value, what is allowed); ``root`` is the model
    the locations start from, ``data`` what was validated (to name a station by its name)."""
    out = []
    errors = exc.errors(include_url=False)
    for err in errors:
        raw = tuple(err["loc"])
        if err["type"] == "too_short" and any(
                len(e["loc"]) > len(raw) and tuple(e["loc"][: len(raw)]) == raw for e in errors):
            continue  # a list whose bad items were left out (they have their own messages)
        loc = tuple(_user_loc(raw, root, data))
        key = prefix + ".".join(loc) if loc else prefix.rstrip(".") or "(case)"
        value = err.get("input", _MISSING)
        kind = err["type"]
        msg = err["msg"]
        if kind == "extra_forbidden":
            msg = unknown_key_text(loc[-1] if loc else "", _fields_at(raw[:-1], root))
        elif kind == "missing":
            msg = "required, not given (set it, or start from a preset)"
            value = _MISSING
        elif kind in ("union_tag_invalid", "union_tag_not_found"):
            key = f"{key}.{err['ctx']['discriminator'].strip(chr(39))}"
            value = err["ctx"].get("tag", _MISSING)
            msg = ("unknown model; allowed: " if kind == "union_tag_invalid" else "required: ") + (
                "rigid_3dof (or A), rigid_5dof (or B)")
        elif kind in ("too_long", "too_short") and isinstance(value, (list, tuple)):
            names = [x.get("name", i) if isinstance(x, dict) else x for i, x in enumerate(value)]
            value = names if all(isinstance(x, dict) for x in value) else value
            ctx = err.get("ctx", {})
            limit = (f"at most {ctx.get('max_length')}" if kind == "too_long"
                     else f"at least {ctx.get('min_length')}")
            msg = f"{len(names)} given; allowed: {limit}" + (
                " (this model's stations)" if loc[-1:] == ("stations",) else "")
        elif kind in _BOUNDS:
            msg = f"must be {_BOUNDS[kind]} {_limit_text(loc[-1] if loc else '', err['ctx'])}"
        elif kind in ("finite_number",):
            msg = "must be a finite number (NaN and infinity are not allowed)"
        elif kind == "value_error":
            msg = msg.removeprefix("Value error, ")
            if isinstance(value, dict):
                value = _MISSING
            # A check across a section's fields names the field it concerns first (the
            # machine's: "stations.lower.height_m = 0.3: …"): the key is that field's.
            if (m := _SUBKEY.match(msg)) and isinstance(err.get("input"), dict):
                key, msg = f"{key}.{m[1]}", m[3]
                try:
                    value = get_dotted(err["input"], m[1])
                except KeyError:
                    value = m[2] if m[2] is not None else _MISSING
                if isinstance(value, (list, tuple)) and all(isinstance(x, dict) for x in value):
                    value = [x.get("name") for x in value]
        elif isinstance(value, dict):
            value = _MISSING
        out.append((key, value, msg))
    return out


def case_schema_version(case: dict[str, Any]) -> Any:
    """The schema a case file's content is written in: its ``schema_version``, else 2 when it
    has a ``machine`` or ``output`` section, else 1 (every file before schema 2)."""
    if "schema_version" in case:
        return case["schema_version"]
    return SCHEMA_VERSION if ("machine" in case or "output" in case) else SCHEMA_VERSION_1


def _finite_problems(data: dict[str, Any]) -> list[tuple[str, Any, str]]:
    return [(key, value, "must be a finite number (NaN and infinity are not allowed)")
            for key, value in flatten_dotted(data)
            if isinstance(value, float) and not math.isfinite(value)]


def _validate(model: type[BaseModel], data: dict[str, Any]):
    if problems := _finite_problems(data):
        raise ConfigError(problems)
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(problems_from_validation(exc, root=model, data=data)) from None


def config_from_data(data: dict[str, Any]) -> Config:
    """A validated case from complete content in either schema (a run file's or a study's
    stored case, a preset's parameters): schema 1 is checked in its own keys and upgraded. A
    stored case from before the spin frame is given the inertial frame it ran in."""
    data = with_pre_spin_frame_policy(data)
    if case_schema_version(data) == SCHEMA_VERSION_1:
        return _validate(Config, upgrade(_validate(ConfigV1, data)))
    return _validate(Config, data)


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


def unknown_dotted_key_text(key: str, root: type[BaseModel] = Config, data: Any = None) -> str:
    """The unknown-key text for a dotted key, at the first part that does not exist (a list
    part: no item of that name or index in ``data``)."""
    parts = key.split(".")
    node = data
    for i, part in enumerate(parts):
        where = ".".join(parts[: i + 1])
        if _walk(tuple(parts[:i]), root)[1]:
            items = node if isinstance(node, (list, tuple)) else []
            names = [str(x.get("name", j)) if isinstance(x, dict) else str(j)
                     for j, x in enumerate(items)]
            if part != "*" and part not in names and not (part.isdigit() and int(part) < len(names)):
                text = (f"no item {part!r} here; the items are {', '.join(names)} (a name, an "
                        "index or * for all)") if names else "no item of that name here"
                return text if where == key else f"{where!r}: {text}"
            node = next((x for j, x in enumerate(items) if part in (names[j], str(j))),
                        items[0] if items else None)
            continue
        allowed = _fields_at(tuple(parts[:i]), root)
        if part not in allowed:
            text = unknown_key_text(part, allowed)
            return text if where == key else f"{where!r}: {text}"
        if isinstance(node, dict) and not node.get(part) and i > 0 and (
                parts[i - 1] == "bearing" and part in ("row", "roller")) and i + 1 < len(parts):
            # The other kind's table: a bearing changes kind whole (model.md §14).
            kind = node.get("kind", "ball")
            text = (f"this station's bearing is of kind {kind!r}, which has no {part} table: a "
                    "bearing of another kind is given whole (its kind and its row or roller "
                    "table), not key by key")
            return f"{where!r}: {text}"
        if isinstance(node, dict) and part not in node and root is Config and (
                model := _model_of(data)):
            # A key of the schema, but of another model than the case's.
            text = f"not a key of model {model}'s {'.'.join(parts[:i]) or 'case'}"
            return text if where == key else f"{where!r}: {text}"
        node = node.get(part) if isinstance(node, dict) else None
    return "unknown key"


def _model_of(data: Any) -> str | None:
    machine = data.get("machine") if isinstance(data, dict) else None
    model = machine.get("model") if isinstance(machine, dict) else None
    return model if isinstance(model, str) else None


def apply_overrides(data: dict[str, Any], overrides: dict[str, Any],
                    root: type[BaseModel] = Config) -> list[tuple[str, Any, str]]:
    """Set dotted keys in a case tree, values converted to SI (unit strings allowed); the
    problems (unknown key, bad unit) instead of an exception, so all are reported at once."""
    problems = []
    # A change of model first: the other keys may be ones only the new model has.
    for key, value in sorted(overrides.items(), key=lambda kv: kv[0] != "machine.model"):
        try:
            if root is Config:
                _own_bearing(data, key)
            # A table given as the value (a whole support) converts key by key.
            set_dotted(data, key, convert_tree(value, key + ".") if isinstance(value, dict)
                       else to_si(key, value))
            if key == "machine.model" and root is Config:
                _reshape_machine(data["machine"])
        except UnitError as exc:
            problems.append((exc.key, exc.value, str(exc).split(": ", 1)[1]))
        except KeyError:
            problems.append((key, value, unknown_dotted_key_text(key, root, data)))
    return problems


def _own_bearing(data: dict[str, Any], key: str) -> None:
    """Before a key inside a later station's bearing or thermal table is set: a station that
    repeats the first station's gets a copy of it to change
    (``machine.stations.lower.bearing.row.…``, ``machine.stations.lower.thermal.…``)."""
    import copy

    parts = key.split(".")
    if len(parts) < 5 or parts[:2] != ["machine", "stations"] or parts[3] not in (
            "bearing", "thermal"):
        return
    table = parts[3]
    items = (data.get("machine") or {}).get("stations")
    if not isinstance(items, (list, tuple)) or not items or not isinstance(items[0], dict):
        return
    for i, st in enumerate(items):
        if i > 0 and isinstance(st, dict) and parts[2] in (st.get("name"), str(i), "*") and (
                st.get(table) is None) and isinstance(items[0].get(table), dict):
            st[table] = copy.deepcopy(items[0][table])


def _reshape_machine(machine: dict[str, Any]) -> None:
    """A machine's content after its ``model`` was changed: the new model's rotor defaults
    filled in where a key is missing, and the rotor keys only the old model has dropped (the
    new model has no use for them; its stations are checked as they are)."""
    from .config import MODEL_ALIASES, Rigid3DOFMachine, Rigid5DOFMachine

    classes = {_tag_of(c): c for c in (Rigid3DOFMachine, Rigid5DOFMachine)}
    tag = machine.get("model")
    new = classes.get(MODEL_ALIASES.get(tag, tag)) if isinstance(tag, str) else None
    if new is not None:
        # The new model's own machine settings at their defaults (so that a key of them can be
        # set in the same breath: --set machine.model=rigid_5dof --set machine.drag...).
        for name, f in new.model_fields.items():
            if name not in machine and not f.is_required():
                d = f.get_default(call_default_factory=True)
                machine[name] = d.model_dump(mode="python") if isinstance(d, BaseModel) else d
    rotor = machine.get("rotor")
    if new is None or not isinstance(rotor, dict):
        return
    fields = new.model_fields["rotor"].annotation.model_fields
    known = {n for c in classes.values() for n in c.model_fields["rotor"].annotation.model_fields}
    for name in list(rotor):
        if name not in fields and name in known:
            del rotor[name]
    for name, f in fields.items():
        if name not in rotor and not f.is_required():
            rotor[name] = f.default


# Sections of a case file that describe a study of the case, read by their own commands
# (``rotordrop sweep``, ``rotordrop calibrate``, ``rotordrop estimate``'s record); the case
# itself is the rest.
STUDY_SECTIONS = ("sweep", "calibrate", "record")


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


def toml_lines(data: dict[str, Any], notes: dict[str, str] | None = None) -> list[str]:
    """A nested case dict as TOML lines: tables, a list of tables (the stations) as an array of
    tables, unset values (None) as comments; ``notes``: dotted key (a station by its name) →
    a comment after its value."""
    notes = notes or {}
    lines: list[str] = []

    def is_tables(v: Any) -> bool:
        return isinstance(v, (list, tuple)) and bool(v) and all(isinstance(x, dict) for x in v)

    def table(name: str, key: str, node: dict[str, Any], header: str | None = None) -> None:
        if header or name:
            lines.append("")
            lines.append(header or f"[{name}]")
        for k, v in node.items():
            if isinstance(v, dict) or is_tables(v):
                continue
            note = f"  # {notes[key + k]}" if key + k in notes else ""
            lines.append(f"# {k} not set (default)" if v is None else f"{k} = {_toml_value(v)}{note}")
        for k, v in node.items():
            sub = f"{name}.{k}" if name else k
            if isinstance(v, dict):
                table(sub, f"{key}{k}.", v)
            elif is_tables(v):
                for i, item in enumerate(v):
                    table(sub, f"{key}{k}.{item.get('name', i)}.", item, header=f"[[{sub}]]")

    table("", "", data)
    return lines


def config_to_toml(cfg: Config) -> str:
    """The complete validated case as TOML (SI values; unset optional values as comments; the
    stations as an array of tables).

    ``load_config`` of this text gives back an equal ``Config``: floats are written with
    ``repr``, which round-trips exactly.
    """
    lines = [f"# rotordrop case, complete and validated (SI units); parameter set {cfg.parameter_set!r}"]
    lines += toml_lines(cfg.model_dump(mode="python"))
    return "\n".join(lines) + "\n"
