"""``rotordrop simulate``: one touchdown from a case file and/or a preset, to a run file."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any

import typer

from ._app import (
    EXIT_INTERRUPTED,
    EXIT_NUMERICAL,
    EXIT_VERDICT,
    app,
    check_outputs,
    check_plausible,
    fail,
)


def summary_table(summary: dict[str, Any]) -> str:
    """The summary as an aligned two-column table with the unit each key names."""
    from ..units import si_unit_of

    width = max(len(k) for k in summary)
    lines = []
    for key, value in summary.items():
        unit = si_unit_of(key)
        if isinstance(value, float):
            text = "n/a" if math.isnan(value) else f"{value:.6g}"
        elif isinstance(value, list):
            text = ", ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in value)
        else:
            text = str(value)
        lines.append(f"  {key:{width}s}  {text}{' ' + unit[0] if unit and text != 'n/a' else ''}")
    return "\n".join(lines)


def resolve_case(case: Path | None, preset: str | None, sets: list[str] | None,
                 t_end: float | str | None):
    """The validated case from the CLI layering preset → file → --set → --t-end."""
    from ..casefile import parse_set_option, read_case_file, split_study_sections
    from ..cases import build_config

    # The --set items first: "--set key 35" leaves 35 as the case argument, and the error
    # should be about the missing "=", not about a case file named 35.
    overrides = dict(parse_set_option(s) for s in sets or [])
    data = read_case_file(case) if case is not None else {}
    data, study = split_study_sections(data)
    for name in study:
        typer.echo(f"note: the case file's [{name}] section is for `rotordrop {name}`; "
                   "simulating the case itself", err=True)
    if case is not None:
        data.setdefault("name", case.stem)
    if case is None and preset is None:
        preset = "sun2021"
        typer.echo("note: no case file or --preset given: running the preset 'sun2021' (the "
                   "paper's machine)", err=True)
    if t_end is not None:
        try:
            overrides["stop.t_end_s"] = float(t_end)
        except ValueError:
            overrides["stop.t_end_s"] = t_end  # a quantity with its unit, converted like --set
    return build_config(data, preset=preset, overrides=overrides)


@app.command()
def simulate(
    case: Annotated[Path | None, typer.Argument(help="TOML case file")] = None,
    preset: Annotated[str | None, typer.Option(help="parameter set (default sun2021)")] = None,
    set_: Annotated[list[str] | None, typer.Option(
        "--set", help="KEY=VALUE override, VALUE in SI or with units ('0.2 mm')")] = None,
    t_end: Annotated[str | None, typer.Option(
        "--t-end", help="end time: seconds, or with a unit ('500 ms')")] = None,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="run file (.nc)")] = None,
    summary_json: Annotated[Path | None, typer.Option(help="write the summary as JSON")] = None,
    quiet: Annotated[bool, typer.Option("--quiet", help="no progress bar or table")] = False,
    strict: Annotated[bool, typer.Option(
        "--strict", help="an implausible value (a likely unit slip) is an error, not a warning")
    ] = False,
    fail_on_verdict: Annotated[bool, typer.Option(
        "--fail-on-verdict", help="exit 3 when the verdict against analysis.limits is fail "
        "(for a test pipeline; by default a fail is a result and exits 0)")] = False,
) -> None:
    """Simulate one touchdown; write its run file and print its summary and, with
    analysis.limits, its verdict."""
    from ..api import simulate as run
    from ..casefile import ConfigError
    from ..runfile import atomic_write
    from ..touchdown.result import summary_json as to_json

    try:
        cfg = resolve_case(case, preset, set_, t_end)
    except ConfigError as exc:
        fail(str(exc))
    check_plausible(cfg, strict)
    check_outputs([(output, "--output"), (summary_json, "--summary-json")], [case])
    try:
        # The run file is written as the run goes (a long run streams into it), atomically.
        res = run(cfg, progress=not quiet, run_file=output)
        if summary_json is not None:
            text = to_json(res.summary) + "\n"
            atomic_write(summary_json, lambda tmp: tmp.write_text(text))
    except KeyboardInterrupt:
        typer.echo("\ninterrupted: no run file written", err=True)
        raise typer.Exit(EXIT_INTERRUPTED) from None
    if not quiet:
        from ..config import friction_tag

        typer.echo(f"rotordrop: {cfg.case_name}, {friction_tag(cfg)}: {res.termination}")
        from ..analysis.summary import shown_summary

        typer.echo(summary_table(shown_summary(res.summary, res.config)))
        if output is not None:
            typer.echo(f"run file: {output}")
    from ..analysis.summary import validity_warnings

    for line in validity_warnings(res.summary, res.config):
        typer.echo(line, err=True)
    from ..analysis.verdict import verdict_lines

    for line in verdict_lines(res.summary):  # the answer (none for a run that is not valid)
        typer.echo(line)
    if res.is_numerical_failure:
        typer.echo(f"error: numerical failure ({res.termination}); the run file, if any, is marked "
                   "valid_result = false", err=True)
        raise typer.Exit(EXIT_NUMERICAL)
    if not res.is_valid:
        typer.echo("error: the run broke an invariant, so it is not a valid result (the run file, "
                   "if any, is marked valid_result = false): "
                   + "; ".join(res.summary.get("invalid_reasons", [])), err=True)
        raise typer.Exit(EXIT_NUMERICAL)
    if fail_on_verdict and res.summary.get("verdict") == "fail":
        raise typer.Exit(EXIT_VERDICT)
