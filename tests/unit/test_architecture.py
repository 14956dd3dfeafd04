"""The layers of docs/architecture.md point one way: no module imports from a layer above its
own (imports inside functions count too)."""

from __future__ import annotations

import ast
from pathlib import Path

import rotordrop

ROOT = Path(rotordrop.__file__).parent

# Lowest first; a module belongs to the first entry that prefixes its name.
LAYERS: tuple[tuple[str, ...], ...] = (
    ("_lazy", "_version", "units"),
    ("bearing",),
    ("solver",),
    ("config", "casefile", "plausibility", "presets", "schema"),
    ("models",),
    ("touchdown", "runfile"),
    ("analysis",),
    ("api",),
    ("sweep", "calibrate", "validation"),
    ("cli", "demo", "__init__", "__main__"),
)
# Imports that still run upwards, each with what removes it. Nothing may be added here.
KNOWN_UPWARD = {
    # The case checks at load time (a start inside the AB, an output plan the run cannot hold)
    # need the model's packer; they move with the configuration split of schema 2.
    ("casefile", "touchdown.pack"),
}


def _layer(module: str) -> int:
    for i, names in enumerate(LAYERS):
        if any(module == n or module.startswith(n + ".") for n in names):
            return i
    raise AssertionError(f"module {module!r} is in no layer of LAYERS")


def _imports():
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
                    names = [a.name for a in node.names]
                elif (node.module or "").startswith("rotordrop"):
                    target = node.module.removeprefix("rotordrop").lstrip(".")
                    names = [a.name for a in node.names]
                else:
                    continue
                for name in names:
                    # ``from . import x`` names a module when x is one.
                    sub = f"{target}.{name}" if target else name
                    yield module, sub if (ROOT / sub.replace(".", "/")).exists() or (
                        ROOT / (sub.replace(".", "/") + ".py")).exists() else (target or "__init__")
            elif isinstance(node, ast.Import):
                for a in node.names:
                    if a.name.startswith("rotordrop."):
                        yield module, a.name.removeprefix("rotordrop.")


def test_no_import_runs_up_the_layers():
    upward = set()
    for module, target in _imports():
        if _layer(target) > _layer(module):
            upward.add((module, target))
    assert upward == KNOWN_UPWARD, sorted(upward - KNOWN_UPWARD)


def test_the_solver_knows_no_model():
    for module, target in _imports():
        if module.startswith("solver"):
            assert target.startswith("solver"), (module, target)
