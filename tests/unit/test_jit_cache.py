"""The compiled code's on-disk cache is stamped with every source file of the compiled packages,
so an edit of a table alone (a ``layout.py``, whose constants are compiled into the kernels)
cannot leave a run on code built from the old one."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import rotordrop
from rotordrop import _jit

ROOT = Path(rotordrop.__file__).parent


def test_every_compiled_module_takes_njit_from_rotordrop_jit():
    users = []
    for path in ROOT.rglob("*.py"):
        text = path.read_text()
        if path.name != "_jit.py" and re.search(r"from numba import[^\n]*\bnjit\b", text):
            users.append(str(path.relative_to(ROOT)))
    assert not users, users


def test_the_cache_of_a_kernel_is_stamped_with_the_compiled_packages():
    from rotordrop.models.rigid_5dof.rhs import evaluate_b
    from rotordrop.solver.integrator import integrate

    for f in (evaluate_b, integrate):
        locator = f._cache._impl._locator
        assert type(locator).__name__.startswith("RotordropStamped"), type(locator)
        _, stamp = locator.get_source_stamp()
        assert stamp == _jit.package_stamp()


def test_every_cached_function_of_the_compiled_packages_is_stamped():
    """Whichever way a module reached numba's njit, each of its cached functions carries the
    stamp (the check above reads the text; this one the dispatchers)."""
    import importlib

    from numba.core.registry import CPUDispatcher

    n = 0
    for path in ROOT.rglob("*.py"):
        rel = path.relative_to(ROOT).with_suffix("")
        if rel.parts[0] not in _jit.COMPILED_PACKAGES:
            continue
        name = ".".join(("rotordrop", *(rel.parts[:-1] if rel.name == "__init__" else rel.parts)))
        module = importlib.import_module(name)
        for obj in vars(module).values():
            cached = obj._cache.__class__.__name__ != "NullCache" if isinstance(
                obj, CPUDispatcher) else False
            if cached and obj.__module__ == name:
                assert type(obj._cache._impl._locator).__name__.startswith("RotordropStamped"), obj
                n += 1
    assert n > 50


def test_the_stamp_changes_with_a_table_and_not_with_other_code(tmp_path):
    copy = tmp_path / "rotordrop"
    shutil.copytree(ROOT, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = _jit.package_stamp(copy)
    layout = copy / "models" / "rigid_5dof" / "layout.py"
    layout.write_text(layout.read_text() + "\n# an edit of the table alone\n")
    assert _jit.package_stamp(copy) != before
    layout.write_text(layout.read_text().replace("\n# an edit of the table alone\n", ""))
    assert _jit.package_stamp(copy) == before
    report = copy / "analysis" / "report.py"  # not compiled: leaves the kernels' caches alone
    report.write_text(report.read_text() + "\n# prose\n")
    assert _jit.package_stamp(copy) == before
