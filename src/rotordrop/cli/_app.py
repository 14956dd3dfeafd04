"""The typer application, shared by the command modules, and its error conventions.

Exit codes: 0 for any valid termination (backward whirl included), 1 for a numerical failure
or an internal error, 2 for invalid input (nothing is computed or written), 130 on Ctrl-C.
"""

from __future__ import annotations

from typing import NoReturn

import typer

EXIT_OK = 0
EXIT_NUMERICAL = 1
EXIT_INPUT = 2
EXIT_INTERRUPTED = 130

app = typer.Typer(add_completion=False, no_args_is_help=True, pretty_exceptions_enable=False,
                  help="Touchdown of an AMB rotor on its auxiliary ball bearing.")

state = {"debug": False}


@app.callback()
def _root(
    debug: bool = typer.Option(False, "--debug", help="show tracebacks of unexpected errors"),
) -> None:
    state["debug"] = debug


def fail(message: str, code: int = EXIT_INPUT) -> NoReturn:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)
