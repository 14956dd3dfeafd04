"""``rotordrop sweep``: a grid or Monte Carlo study, local pool by default, Dask on request."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ._app import EXIT_INTERRUPTED, app, check_outputs, fail


@app.command()
def sweep(
    case: Annotated[Path | None, typer.Argument(help="TOML case file (may hold a [sweep] section)")] = None,
    preset: Annotated[str | None, typer.Option(help="parameter set (default sun2021)")] = None,
    set_: Annotated[list[str] | None, typer.Option("--set", help="KEY=VALUE for every case")] = None,
    grid: Annotated[list[str] | None, typer.Option(
        "--grid", help="KEY=start:stop:n | KEY=log:start:stop:n | KEY=a,b,c")] = None,
    zip_axes: Annotated[bool, typer.Option("--zip", help="zip the grid axes instead of the product")] = False,
    random: Annotated[list[str] | None, typer.Option(
        "--random", help="KEY=uniform:LOW:HIGH | normal:MEAN:SD | lognormal:MU:SIGMA")] = None,
    samples: Annotated[int | None, typer.Option(
        "--samples", min=1, help="random draws per grid point")] = None,
    seed: Annotated[int | None, typer.Option(min=0, help="root seed of the study")] = None,
    output: Annotated[Path, typer.Option("-o", "--output", help="study folder")] = Path("sweep-out"),
    workers: Annotated[int | None, typer.Option(
        min=1, help="local worker processes (default: cores)")] = None,
    scheduler: Annotated[str | None, typer.Option(help="Dask scheduler address, tcp://HOST:PORT")] = None,
    resume: Annotated[bool, typer.Option("--resume", help="continue the study in --output")] = False,
    retry_failed: Annotated[bool, typer.Option(
        "--retry-failed", help="with --resume: run again the cases that ended in an error")] = False,
    force: Annotated[bool, typer.Option(
        "--force", help="run a study of more than a million cases")] = False,
    summaries_only: Annotated[bool, typer.Option(
        "--summaries-only", help="no run file per case (large studies, no shared disk)")] = False,
    serial: Annotated[bool, typer.Option("--serial", help="run in this process")] = False,
    quiet: Annotated[bool, typer.Option("--quiet")] = False,
) -> None:
    """Run a study: every case recorded as it finishes, summary.parquet at the end."""
    from pydantic import ValidationError

    from ..casefile import ConfigError, parse_set_option, read_case_file
    from ..cases import build_config
    from ..sweep import SweepSpec
    from ..sweep import sweep as run_sweep

    try:
        data = read_case_file(case) if case is not None else {}
        if case is not None:
            data.setdefault("name", case.stem)
        section = dict(data.pop("sweep", {}) or {})
        if case is None and preset is None:
            preset = "sun2021"
        cfg = build_config(data, preset=preset, overrides=dict(parse_set_option(s) for s in set_ or []))
        cli = SweepSpec.from_options(grid, random)
        section["grid"] = {**section.get("grid", {}), **{k: v for k, v in cli.grid.items()}}
        section["random"] = {**section.get("random", {}),
                             **{k: v.model_dump() for k, v in cli.random.items()}}
        if zip_axes:
            section["mode"] = "zip"
        if samples is not None:
            section["n_samples"] = samples
        if seed is not None:
            section["seed"] = seed
        spec = SweepSpec(**section)
        spec.grid_points()  # zip length check
    except ConfigError as exc:
        fail(str(exc))
    except ValidationError as exc:
        from ..casefile import problems_from_validation

        fail(str(ConfigError(problems_from_validation(exc, "sweep.", SweepSpec))))
    except ValueError as exc:
        fail(f"sweep: {exc}")
    if not spec.grid and not spec.random:
        fail("sweep: give at least one --grid or --random (or a [sweep] section)")
    if samples is not None and not spec.random:
        fail(f"--samples = {samples}: draws need at least one --random parameter")
    if output.exists() and not output.is_dir():
        fail(f"--output = {str(output)!r}: exists and is not a folder; give a study folder")
    check_outputs([(output / "summary.parquet", "--output")], [case])
    executor = "serial" if serial else (scheduler or "local")
    try:
        res = run_sweep(cfg, spec, executor, out_dir=output, workers=workers, resume=resume,
                        write_runs=not summaries_only, progress=not quiet,
                        retry_failed=retry_failed, force=force)
    except ValueError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        typer.echo(f"\ninterrupted: finished cases are kept in {output}; continue with --resume",
                   err=True)
        _leave_despite_stuck_pool(EXIT_INTERRUPTED)
        raise typer.Exit(EXIT_INTERRUPTED) from None
    if not quiet:
        typer.echo(f"{res!r}\nsummary table: {output / 'summary.parquet'}")
        df = res.table
        if len(df) and "whirl_direction" in df:
            counts = df["whirl_direction"].value_counts().to_dict()
            typer.echo("whirl: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())))


def _leave_despite_stuck_pool(code: int, wait_s: float = 10.0) -> None:
    """Exit now if a thread of the interrupted process pool is still running after ``wait_s``.

    A process pool whose workers were terminated in the middle of a hand-over can leave its
    manager thread waiting for ever, and the interpreter waits for it at exit (seen once in CI
    on Python 3.11: the message printed, the process never ended). Every finished case is on
    disk already, so nothing is lost by not waiting."""
    import os
    import sys
    import threading

    others = [t for t in threading.enumerate()
              if t is not threading.main_thread() and not t.daemon]
    for t in others:
        t.join(timeout=wait_s / max(len(others), 1))
    if any(t.is_alive() for t in others):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
