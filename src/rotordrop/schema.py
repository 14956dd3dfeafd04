"""JSON Schema of a case file, derived from the pydantic models (for editors and checkers)."""

from __future__ import annotations

from typing import Any

from .config import Config
from .units import si_unit_of


def _accept_quantities(node: Any) -> None:
    """Let every unit-suffixed number also be a string with units, as case files allow."""
    if isinstance(node, dict):
        props = node.get("properties")
        if isinstance(props, dict):
            for name, prop in props.items():
                unit = si_unit_of(name)
                if unit is None or not isinstance(prop, dict):
                    continue
                branches = prop.get("anyOf", [prop])
                numeric = [b for b in branches if b.get("type") in ("number", "integer")]
                if not numeric:
                    continue
                keep = {k: prop[k] for k in ("title", "description", "default") if k in prop}
                others = [b for b in branches if b not in numeric]
                num = {k: v for k, v in numeric[0].items() if k not in keep}
                props[name] = {
                    **keep,
                    "anyOf": [num, {"type": "string", "description":
                                    f"{unit[1]} with units, converted to {unit[0]}"}, *others],
                }
            node.pop("required", None)  # a preset supplies what the case leaves out
        for v in node.values():
            _accept_quantities(v)
    elif isinstance(node, list):
        for v in node:
            _accept_quantities(v)


def case_json_schema() -> dict[str, Any]:
    from .presets import available_presets

    schema = Config.model_json_schema()
    _accept_quantities(schema)
    schema["properties"] = {
        "preset": {"type": "string", "enum": available_presets(),
                   "description": "parameter set the case starts from"},
        **schema["properties"],
    }
    schema["title"] = "rotordrop case file"
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return schema
