"""``rotordrop calibrate``: fit bounded parameters to target metrics, write a case file."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from ._app import app, check_outputs, fail


@app.command()
def calibrate(
    spec: Annotated[Path, typer.Argument(help="case file with a [calibrate] section")],
    output: Annotated[Path, typer.Option("-o", "--output", help="calibrated case file (.toml)")] = Path(
        "calibrated.toml"),
    workers: Annotated[int | None, typer.Option(min=1, help="local worker processes")] = None,
    n_coarse: Annotated[int | None, typer.Option("--coarse", min=2, help="coarse sweep points")] = None,
    maxiter: Annotated[int | None, typer.Option(min=0, help="local search iterations")] = None,
) -> None:
    """Coarse sweep of the bounded box, then a local search; the result as a rerunnable case."""
    from ..calibrate import calibrate as run
    from ..calibrate import check_targets, read_spec, write_calibrated_case
    from ..casefile import ConfigError, read_case_file
    from ..cases import build_config

    try:
        data = read_case_file(spec)
        targets, params, opts = read_spec(data)
        data.pop("calibrate")
        base_preset = data.get("preset", "sun2021")
        cfg = build_config(data)
        for p in params:  # every calibrated key must exist and accept both bounds
            build_config(cfg.model_dump(mode="python"), overrides={p.key: p.low})
            build_config(cfg.model_dump(mode="python"), overrides={p.key: p.high})
        check_targets(cfg, targets)
    except ConfigError as exc:
        fail(str(exc))
    check_outputs([(output, "--output")], [spec])
    res = run(cfg, targets, params, n_coarse=n_coarse or int(opts.get("n_coarse", 16)),
              maxiter=maxiter if maxiter is not None else int(opts.get("maxiter", 40)),
              seed=int(opts.get("seed", 0)), executor="local", workers=workers)
    write_calibrated_case(res, output, base_preset, targets, params, str(opts.get("note", "")))
    typer.echo(f"loss {res.loss:.4g} after {res.n_runs} runs")
    for k, v in res.values.items():
        typer.echo(f"  {k} = {v:.6g}")
    typer.echo(f"wrote {output}")
