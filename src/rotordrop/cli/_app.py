"""The typer application, shared by the command modules, and its error conventions.

Exit codes: 0 for any valid termination (backward whirl included), 1 for a numerical failure
or an internal error, 2 for invalid input (nothing is computed or written), 130 on Ctrl-C.
"""

from __future__ import annotations

from pathlib import Path
from typing import NoReturn

import typer

EXIT_OK = 0
EXIT_NUMERICAL = 1
EXIT_INPUT = 2
EXIT_VERDICT = 3  # --fail-on-verdict: a run whose verdict is fail (a result, not an error)
EXIT_INTERRUPTED = 130

# No rich markup: help texts hold TOML tables ("[sweep]") and units in brackets, printed as is.
app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  rich_markup_mode=None,
                  help="Touchdown of an AMB rotor on its auxiliary ball bearing.")

state = {"debug": False}


def _print_version(value: bool) -> None:
    if value:
        from .._version import __version__

        typer.echo(f"rotordrop {__version__}")
        raise typer.Exit(EXIT_OK)


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="show tracebacks of unexpected errors"),
    version: bool = typer.Option(False, "--version", is_eager=True, callback=_print_version,
                                 help="print rotordrop's version and exit"),
) -> None:
    state["debug"] = debug


def fail(message: str, code: int = EXIT_INPUT) -> NoReturn:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


def check_plausible(cfg, strict: bool) -> None:
    """Warn of every value outside its plausible range (naming the unit it was likely meant
    in); with ``--strict`` they are errors (exit 2, nothing computed)."""
    from ..plausibility import implausible_values

    found = implausible_values(cfg)
    if strict and found:
        fail("implausible case (--strict):\n" + "\n".join(f"  {f.message()}" for f in found))
    for f in found:
        typer.echo(f"warning: {f.message()}", err=True)


def check_outputs(outputs: list[tuple[Path | None, str]], inputs: list[Path | None] = ()) -> None:
    """Refuse, before anything is computed, an output that would destroy something: one that is
    an input of the same command, two outputs with the same path, an existing path that is not
    a regular file (a folder, a symlink, a device, a FIFO), or a folder that cannot be written.
    Outputs are then written through a temporary file beside them and renamed."""
    import os

    seen: dict[str, str] = {}
    for path, option in outputs:
        if path is None:
            continue
        shown = f"{option} = {str(path)!r}"
        if path.is_symlink():
            fail(f"{shown}: is a symbolic link; give the path of a regular file")
        if path.exists() and not path.is_file():
            fail(f"{shown}: exists and is not a regular file (a folder, device or FIFO); "
                 "give a file name")
        real = os.path.realpath(path)
        for src in inputs:
            if src is not None and os.path.exists(src) and os.path.realpath(src) == real:
                fail(f"{shown}: is an input of this command; give another file name")
        if real in seen:
            fail(f"{shown}: the same file as {seen[real]}; give each output its own name")
        seen[real] = option
        parent = path.parent if str(path.parent) else Path(".")
        probe = parent
        while not probe.exists() and probe != probe.parent:
            probe = probe.parent
        if not probe.is_dir() or not os.access(probe, os.W_OK | os.X_OK):
            fail(f"{shown}: its folder {str(parent)!r} cannot be written")
