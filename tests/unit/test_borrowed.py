"""The kernels compiled without reference counting (``_jit.njit(borrowed=True)``) only borrow
arrays: Numba refuses to compile one that makes an array, and none returns one (a caller that
counts references would release a returned array once too often: freed memory, silently)."""

from __future__ import annotations

import importlib

import numpy as np
import pytest
from numba import types
from numba.core.registry import CPUDispatcher

import rotordrop
from rotordrop import _jit

ROOT = rotordrop.__file__.rsplit("/", 1)[0]


def _holds_array(ty) -> bool:
    """Whether a Numba type is an array or holds one (a tuple, a named tuple, an optional)."""
    if isinstance(ty, types.Array):
        return True
    if isinstance(ty, types.BaseTuple):
        return any(_holds_array(t) for t in ty.types)
    if isinstance(ty, types.Optional):
        return _holds_array(ty.type)
    return False


def _borrowed_dispatchers() -> list[CPUDispatcher]:
    from pathlib import Path

    out = []
    for path in Path(ROOT).rglob("*.py"):
        rel = path.relative_to(ROOT).with_suffix("")
        if rel.parts[0] not in _jit.COMPILED_PACKAGES:
            continue
        name = ".".join(("rotordrop", *(rel.parts[:-1] if rel.name == "__init__" else rel.parts)))
        for obj in vars(importlib.import_module(name)).values():
            if isinstance(obj, CPUDispatcher) and obj.targetoptions.get("_nrt") is False:
                out.append(obj)
    return out


def _array_returning(dispatchers) -> list[str]:
    return [f"{d.py_func.__module__}.{d.py_func.__qualname__}{sig}"
            for d in dispatchers for sig in d.nopython_signatures if _holds_array(sig.return_type)]


def test_the_check_finds_a_borrowed_function_that_returns_an_array():
    """Numba refuses to return a view from such a function, but not its argument itself."""

    @_jit.njit(borrowed=True)
    def leaks(a):
        return a

    leaks(np.zeros(3))
    assert _array_returning([leaks]) and not _array_returning([_jit.njit(borrowed=True)(
        lambda a: a[0])])


def test_a_borrowed_function_cannot_make_an_array():
    @_jit.njit(borrowed=True)
    def makes(n):
        return np.zeros(n).sum()

    # Numba's refusal: while typing the array's constructor, or else while lowering it
    with pytest.raises(Exception, match=r"Only accept returning of array passed|NRT required"):
        makes(3)


def test_every_borrowed_function_says_it_returns_no_array():
    """Read from the source: each borrowed function is annotated with what it returns, and that
    names no array (the compiled check below sees only the signatures compiled in this process;
    a kernel's callees come from the cache inside it)."""
    import ast
    from pathlib import Path

    n = 0
    bad = []
    for path in Path(ROOT).rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.FunctionDef) and any(
                    "borrowed=True" in ast.unparse(d) for d in node.decorator_list):
                n += 1
                ret = ast.unparse(node.returns) if node.returns is not None else None
                if ret is None or "ndarray" in ret or "Array" in ret:
                    bad.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} -> {ret}")
    assert n > 100
    assert bad == []


def test_no_borrowed_kernel_returns_an_array():
    """Over every signature compiled by a run of each model (the integrator's own, the
    right-hand sides and the functions the drivers call directly)."""
    import rotordrop as rd

    for preset in ("sun2021", "sun2021_b"):
        rd.simulate(rd.load_preset(preset).with_overrides({"stop.t_end_s": 0.002}))
    borrowed = _borrowed_dispatchers()
    names = {d.py_func.__qualname__ for d in borrowed}
    # the hot path is borrowed: the loop, a step, both models' right-hand sides, a bearing row
    assert {"_advance", "rk_step", "evaluate", "evaluate_b", "row_forces_sjovall"} <= names
    assert sum(len(d.nopython_signatures) for d in borrowed) >= 4
    assert _array_returning(borrowed) == []
