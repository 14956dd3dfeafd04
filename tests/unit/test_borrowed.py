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
        if rel.parts[0] not in (*_jit.COMPILED_PACKAGES, "analysis"):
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
    first = _jit.njit(borrowed=True)(lambda a: a[0])
    first(np.zeros(3))
    assert _array_returning([leaks]) and not _array_returning([first])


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


COLD_RUN = r"""
import json
from rotordrop.models.jeffcott import parameters, simulate
from rotordrop.analysis.damage import rainflow
simulate(parameters(mass_kg=10.0, stiffness_N_m=1e5, damping_N_s_m=400.0, unbalance_kg_m=1e-4,
                    spin_speed_rad_s=150.0, clearance_m=1e-4, contact_stiffness_N_m=1e8,
                    contact_damping_s=1e-5, friction_coefficient=0.1, journal_radius_m=0.02),
         0.2)
rainflow([0.0, 1.0, -1.0, 2.0])
import test_borrowed as tb
borrowed = tb._borrowed_dispatchers()
print(json.dumps({"compiled": sorted({d.py_func.__qualname__ for d in borrowed
                                      if d.nopython_signatures}),
                  "returning": tb._array_returning(borrowed)}))
"""


def test_no_borrowed_kernel_returns_an_array(tmp_path):
    """Over every signature compiled by a run of the worked-example model and a rainflow count
    from an empty cache (in a fresh process: a kernel loaded from the cache brings none of its
    callees' signatures): the integrator's loop, its step, events, output and peaks."""
    import json
    import os
    import subprocess
    import sys
    from pathlib import Path

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
           "PYTHONPATH": os.pathsep.join([str(Path(__file__).parent),
                                          os.environ.get("PYTHONPATH", "")])}
    out = subprocess.run([sys.executable, "-c", COLD_RUN], env=env, capture_output=True,
                         text=True, check=True, timeout=600)
    res = json.loads(out.stdout.strip().splitlines()[-1])
    assert {"_advance", "rk_step", "dense_state", "locate_event", "locate_peaks", "log_contacts",
            "_count_reversals"} <= set(res["compiled"])
    assert len(res["compiled"]) > 20
    assert res["returning"] == []
