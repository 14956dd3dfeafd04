"""Command-line interface: ``rotordrop bearing | params | simulate | sweep | plot | report |
calibrate | synth-record | estimate | forces | warm-cache``."""

from __future__ import annotations

import sys

from . import analysis as _analysis  # noqa: F401  (registers the commands)
from . import bearing as _bearing  # noqa: F401
from . import cache as _cache  # noqa: F401
from . import calibrate as _calibrate  # noqa: F401
from . import estimate as _estimate  # noqa: F401
from . import params as _params  # noqa: F401
from . import simulate as _simulate  # noqa: F401
from . import sweep as _sweep  # noqa: F401
from ._app import EXIT_NUMERICAL, app, state
from .bearing import bearing_table

__all__ = ["app", "bearing_table", "main"]


def main() -> None:
    # typer's standalone mode already turns usage errors into exit 2 and Ctrl-C into 130;
    # what is left is an unexpected error, shown without a traceback unless --debug.
    try:
        app(prog_name="rotordrop")
    except OSError as exc:
        if state["debug"]:
            raise
        # The file system failed us (a full disk, a vanished folder): say so, not "internal".
        where = f" ({exc.filename})" if exc.filename else ""
        print(f"error: {exc.strerror or exc}{where}; nothing was left under the output's name",
              file=sys.stderr)
        sys.exit(EXIT_NUMERICAL)
    except Exception as exc:
        if state["debug"]:
            raise
        print(f"error: internal error ({exc.__class__.__name__}: {exc}); rerun with --debug "
              "for the traceback", file=sys.stderr)
        sys.exit(EXIT_NUMERICAL)
