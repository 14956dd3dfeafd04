"""``rotordrop warm-cache``: the compiled kernels built ahead of a first run."""

from __future__ import annotations

from typing import Annotated

import typer

from ._app import app, fail


@app.command("warm-cache")
def warm_cache_command(
    model: Annotated[list[str] | None, typer.Option(
        "--model", help="a model to build (repeatable): rigid_3dof, rigid_5dof, flexible; "
        "default all")] = None,
) -> None:
    """Compile each model's integrator into numba's on-disk cache now, so that a first run
    does not spend its first minutes compiling (make's install step runs this; after a pip
    install, run it once)."""
    from ..warm import WARM_PRESETS, warm_cache

    if bad := [m for m in model or [] if m not in WARM_PRESETS]:
        fail(f"--model {', '.join(bad)}: allowed {', '.join(WARM_PRESETS)}")
    for name, seconds in warm_cache(model or None).items():
        typer.echo(f"{name}: ready ({seconds:.1f} s)")
