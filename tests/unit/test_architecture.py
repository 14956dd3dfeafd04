"""The layers of docs/architecture.md point one way: no module imports from a layer above its
own (imports inside functions count too, and so do strings that name a module: registries,
lazy exports, ``importlib``)."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import rotordrop

ROOT = Path(rotordrop.__file__).parent

# Lowest first; a module belongs to the first entry that prefixes its name.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("_lazy", "_version", "_jit", "units"),
    ("bearing", "fe"),
    ("solver",),
    ("config", "config_v1", "casefile", "overrides", "plausibility", "presets", "schema"),
    ("models", "thermal"),
    ("touchdown", "runfile", "cases", "record"),
    ("analysis",),
    ("api",),
    ("sweep", "calibrate", "validation", "estimate", "estimate_sbi", "estimate_report",
     "reconstruct", "warm"),
    ("cli", "demo", "__init__", "__main__"),
)
# Imports that still run upwards, each with what removes it. Nothing may be added here.
KNOWN_UPWARD: set[tuple[str, str]] = set()


def _layer(module: str) -> int:
    for i, names in enumerate(LAYERS):
        if any(module == n or module.startswith(n + ".") for n in names):
            return i
    raise AssertionError(f"module {module!r} is in no layer of LAYERS")


def _is_module(name: str) -> bool:
    path = ROOT / name.replace(".", "/")
    return path.with_suffix(".py").exists() or (path / "__init__.py").exists()


def _imports():
    """(module, imported module) for every import statement, and for every string that names a
    module of the package (``importlib.import_module``, registries, lazy exports)."""
    for path in ROOT.rglob("*.py"):
        rel = path.relative_to(ROOT).with_suffix("")
        parts = list(rel.parts)
        is_pkg = parts[-1] == "__init__"
        module = ".".join(parts[:-1] if is_pkg and len(parts) > 1 else parts)
        package = parts[:-1]
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = package[: len(package) - node.level + 1]
                    target = ".".join(base + ([node.module] if node.module else []))
                elif (node.module or "").startswith("rotordrop"):
                    target = node.module.removeprefix("rotordrop").lstrip(".")
                else:
                    continue
                for a in node.names:
                    # ``from . import x`` names a module when x is one.
                    sub = f"{target}.{a.name}" if target else a.name
                    yield module, sub if _is_module(sub) else (target or "__init__")
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.name == "rotordrop":
                        yield module, "__init__"
                    elif a.name.startswith("rotordrop."):
                        yield module, a.name.removeprefix("rotordrop.")
            elif isinstance(node, ast.Constant) and isinstance(node.value, str):
                v = node.value
                if re.fullmatch(r"rotordrop(\.\w+)+", v):
                    yield module, v.removeprefix("rotordrop.")
                elif re.fullmatch(r"\.\w+(\.\w+)*", v):
                    sub = ".".join([*package, v[1:]])
                    if _is_module(sub):
                        yield module, sub


def test_no_import_runs_up_the_layers():
    upward = set()
    for module, target in _imports():
        if _layer(target) > _layer(module):
            upward.add((module, target))
    assert upward == KNOWN_UPWARD, sorted(upward - KNOWN_UPWARD)


def test_the_solver_knows_no_model():
    """The solver imports its own modules and the foundation's (``_jit``), nothing else: no
    model, no bearing physics, no inputs."""
    for module, target in _imports():
        if module.startswith("solver"):
            assert target.startswith("solver") or _layer(target) == 0, (module, target)
