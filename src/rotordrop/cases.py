"""A case assembled from its layers (preset → case file → ``--set`` → Python overrides),
validated once and checked against its model before any compute starts.

Above :mod:`rotordrop.touchdown` (the checks need the model's packer: a start inside an AB, an
output plan the run cannot hold); the reading and writing of case files is
:mod:`rotordrop.casefile`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from .casefile import (
    ConfigError,
    _deep_merge,
    apply_overrides,
    problems_from_validation,
    read_case_file,
    split_study_sections,
)
from .config import SCHEMA_VERSION, Config, flatten_dotted
from .units import UnitError, convert_tree


def build_config(
    case: dict[str, Any] | None = None,
    *,
    preset: str | None = None,
    overrides: dict[str, Any] | None = None,
) -> Config:
    """Layer preset → case dict → dotted overrides, convert units, validate once.

    ``preset`` wins over the case's own ``preset`` key; with neither, the case must be complete.
    """
    from .presets import available_presets, load_preset

    case = dict(case or {})
    problems: list[tuple[str, Any, str]] = []
    file_preset = case.pop("preset", None)
    name = preset if preset is not None else file_preset
    if name is not None and not isinstance(name, str):
        raise ConfigError([("preset", name, "must be the name of a preset: "
                            + ", ".join(available_presets()))])
    version = case.get("schema_version", SCHEMA_VERSION)
    if version != SCHEMA_VERSION:
        raise ConfigError([("schema_version", version, f"this rotordrop reads schema_version "
                            f"{SCHEMA_VERSION}")])
    try:
        base = load_preset(name).model_dump(mode="python") if name is not None else {}
    except KeyError:
        raise ConfigError([("preset", name, "no such preset; available: "
                            + ", ".join(available_presets()))]) from None
    try:
        converted = convert_tree(case)
    except UnitError as exc:
        raise ConfigError([(exc.key, exc.value, str(exc).split(": ", 1)[1])]) from None
    data = _deep_merge(base, converted)
    problems += apply_overrides(data, overrides or {})
    if problems:
        raise ConfigError(problems)
    for key, value in flatten_dotted(data):
        if isinstance(value, float) and not math.isfinite(value):
            problems.append((key, value, "must be a finite number (NaN and infinity are not allowed)"))
    if problems:
        raise ConfigError(problems)
    try:
        cfg = Config.model_validate(data)
    except ValidationError as exc:
        raise ConfigError(problems_from_validation(exc)) from None
    from .touchdown.pack import initial_contact_problems, output_plan_problems

    if problems := initial_contact_problems(cfg) + output_plan_problems(cfg):
        # A refused plan is often a unit slip elsewhere (18000 meant as rpm needs a 29 kHz
        # output): name the implausible values beside it.
        from .plausibility import implausible_values

        problems += [(f.key, f.value, f.message().split(" is ", 1)[1])
                     for f in implausible_values(cfg)]
        raise ConfigError(problems)
    return cfg



def load_config(
    path: str | Path, *, preset: str | None = None, overrides: dict[str, Any] | None = None
) -> Config:
    """The validated configuration of a TOML case file (see ``examples/``); unless the file has
    a ``name``, the case is named after the file. A ``[sweep]`` or ``[calibrate]`` section
    (a study of the case) is left to its command."""
    data, _ = split_study_sections(read_case_file(path))
    data.setdefault("name", Path(path).stem)
    return build_config(data, preset=preset, overrides=overrides)


