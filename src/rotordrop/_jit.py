"""``njit`` for rotordrop's compiled code, with an on-disk cache that knows what it depends on.

Numba checks a cached function only against its own source file. A kernel's constants come from
other files (the tables of ``models/*/layout.py``, the bearing's row layout), and its callees
are compiled into it: after an edit of a table alone, the cache would serve code built with the
old indices, silently wrong. Here every cached function of the compiled packages (``bearing``,
``solver``, ``models``) is stamped with a digest of all their source files as well, so an edit of
any of them compiles anew. Every compiled module of rotordrop takes ``njit`` from here (the
architecture test checks it).
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

from numba import njit as _numba_njit
from numba.core import caching

_ROOT = Path(__file__).resolve().parent
COMPILED_PACKAGES = ("bearing", "solver", "models")


def package_stamp(root: Path = _ROOT) -> str:
    """SHA-256 over the names and bytes of every source file of the compiled packages.

    An install without its sources as files (zipped) gives the version alone: its cache then
    rests on numba's own per-file stamp, as everywhere outside rotordrop."""
    h = hashlib.sha256()
    files = [path for folder in COMPILED_PACKAGES for path in sorted((root / folder).rglob("*.py"))]
    if not files:
        from ._version import __version__

        return f"no sources as files: rotordrop {__version__}"
    for path in files:
        h.update(str(path.relative_to(root)).encode())
        h.update(path.read_bytes())
    return h.hexdigest()


@functools.lru_cache(maxsize=1)
def _stamp() -> str:
    return package_stamp()


def _inside(py_file: str) -> bool:
    try:
        rel = Path(py_file).resolve().relative_to(_ROOT)
    except ValueError:
        return False
    return rel.parts[0] in COMPILED_PACKAGES


def _stamped(base: type) -> type:
    """A subclass of one of numba's cache locators that also stamps with ``package_stamp``,
    and takes only functions of the compiled packages (the others go to numba's own)."""

    class Stamped(base):
        @classmethod
        def from_function(cls, py_func, py_file):
            if not _inside(py_file):
                return None
            return super().from_function(py_func, py_file)

        def get_source_stamp(self):
            return super().get_source_stamp(), _stamp()

    Stamped.__name__ = Stamped.__qualname__ = f"RotordropStamped{base.__name__}"
    return Stamped


def _install() -> None:
    impl = getattr(caching, "CacheImpl", None) or caching._CacheImpl  # numba ≥ 0.61 / older
    if any(getattr(c, "__name__", "").startswith("RotordropStamped")
           for c in impl._locator_classes):
        return
    impl._locator_classes = [*map(_stamped, impl._locator_classes), *impl._locator_classes]


_install()


def njit(*args, borrowed: bool = False, **options):
    """Numba's ``njit``; ``borrowed=True`` compiles without reference counting (Numba's NRT).

    Numba counts the references of every array a function binds, views and arguments alike,
    with two atomic instructions each; on the integrator's hot path (the right-hand sides, the
    step, the event and output code) those counts took more than half of a step's time. A
    borrowed function only borrows arrays: it may index and slice them, but it must neither
    create an array (Numba refuses to compile that) nor return one (a caller that counts
    references would release it once too often) — the architecture test checks both."""
    if borrowed:
        options["_nrt"] = False
    return _numba_njit(*args, **options)
