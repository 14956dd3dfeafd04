"""``rotordrop synth-record`` and ``rotordrop estimate``: a touchdown record from a run, and the
auxiliary bearing's c_Tf estimated from a record (docs/estimate.md)."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Annotated

import typer

from ._app import app, check_outputs, fail


def _quantity(option: str, value: str, key: str) -> float:
    """A CLI quantity ("2 um", "20kHz") converted as a case key named ``key`` would be."""
    from ..units import UnitError, to_si

    try:
        v = to_si(key, value) if not _plain_number(value) else float(value)
    except UnitError as exc:
        fail(f"{option} = {value!r}: {str(exc).split(': ', 1)[1]}")
    if not (isinstance(v, float) and math.isfinite(v)) or v < 0.0:
        fail(f"{option} = {value!r}: must be a finite quantity >= 0")
    return v


def _plain_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def _json_ready(obj):
    """Plain JSON: numbers as floats, and a non-finite one (no backward whirl found: an infinite
    threshold) as null."""
    if isinstance(obj, dict):
        return {k: _json_ready(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_json_ready(v) for v in obj]
    if isinstance(obj, float):
        return float(obj) if math.isfinite(obj) else None
    return obj


@app.command("synth-record")
def synth_record_command(
    run: Annotated[Path, typer.Argument(help="run file (.nc) of the drop to record")],
    output: Annotated[Path, typer.Option("-o", "--output", help="record file: .csv, .parquet "
                                         "or .nc")] = Path("record.csv"),
    rate: Annotated[str, typer.Option(help="sampling rate, e.g. '20 kHz' (at most the run's "
                                      "output rate)")] = "20 kHz",
    noise: Annotated[str, typer.Option(help="displacement sensors' noise (standard "
                                       "deviation), e.g. '2 um'")] = "0 m",
    quantum: Annotated[str, typer.Option(help="displacement sensors' quantisation step, e.g. "
                                         "'0.1 um'")] = "0 m",
    spin_noise: Annotated[str, typer.Option(help="tachometer noise, e.g. '0.02 rad/s'")] = "0 rad/s",
    seed: Annotated[int, typer.Option(min=0, help="seed of the noise")] = 0,
) -> None:
    """A synthetic touchdown record of a run: its journal x, y at every station and its spin
    speed, resampled, with sensor noise and quantisation."""
    from ..record import synth_record, write_record
    from ..runfile import load_result

    if output.suffix.lower() not in (".csv", ".parquet", ".pq", ".nc"):
        fail(f"--output = {str(output)!r}: the suffix must be .csv, .parquet or .nc")
    rate_hz = _quantity("--rate", rate, "rate_hz")
    if rate_hz <= 0.0:
        fail(f"--rate = {rate!r}: must be above 0")
    noise_m = _quantity("--noise", noise, "noise_m")
    quantum_m = _quantity("--quantum", quantum, "quantum_m")
    spin_noise_rad_s = _quantity("--spin-noise", spin_noise, "noise_rad_s")
    check_outputs([(output, "--output")], [run])
    try:
        res = load_result(run)
    except (ValueError, OSError) as exc:
        fail(f"{run}: {exc}")
    try:
        rec = synth_record(res, rate_hz, noise_m=noise_m, seed=seed, quantum_m=quantum_m,
                           spin_noise_rad_s=spin_noise_rad_s)
    except ValueError as exc:
        fail(str(exc))
    write_record(rec, output)
    typer.echo(f"wrote {output}: {rec.time_s.size} samples at {rate_hz:g} Hz, stations "
               f"{', '.join(rec.planes)}")


# The record and its machine: what the estimate and the reconstruction both read.
RecordArg = Annotated[Path, typer.Argument(help="touchdown record (.csv, .parquet, .nc; a run "
                                           "file too)")]
CaseOption = Annotated[Path | None, typer.Option("--case", help="the machine's case file (its "
                                                 "[record] section names the record's columns)")]
PresetOption = Annotated[str | None, typer.Option(help="the machine as a preset")]


@app.command("estimate")
def estimate_command(
    record: RecordArg,
    case: CaseOption = None,
    preset: PresetOption = None,
    output: Annotated[Path | None, typer.Option("-o", "--output", help="estimate as JSON")] = None,
    margin: Annotated[bool, typer.Option("--margin/--no-margin", help="also the c_Tf at which "
                                         "the machine starts to whirl backward")] = True,
    route: Annotated[str, typer.Option(help="auto (the direct route where the record whirls "
                                       "forward steadily, else the simulation's), direct or "
                                       "simulation")] = "auto",
    report: Annotated[Path | None, typer.Option("--report", help="an HTML report: the estimate, "
                                                "the spin-down's fit, the contact forces from "
                                                "the record over the drop simulated at the "
                                                "estimate")] = None,
) -> None:
    """Estimate the auxiliary bearing's friction torque coefficient c_Tf from a recorded
    touchdown (the direct route: the spin-down in co-rotating forward whirl), with its
    interval and the machine's health margin."""
    from ..estimate import estimate
    from ..record import read_record

    if output is not None and output.suffix.lower() != ".json":
        fail(f"--output = {str(output)!r}: the estimate is written as .json")
    if report is not None and report.suffix.lower() not in (".html", ".htm"):
        fail(f"--report = {str(report)!r}: the report is written as .html")
    cfg, spec = _machine(case, preset, "the estimate")
    check_outputs([(output, "--output"), (report, "--report")], [record, case])
    try:
        rec = read_record(record, spec)
        out = estimate(rec, cfg, margin=margin, route=route)
    except (ValueError, OSError) as exc:
        fail(str(exc))
    e = out["friction_torque_coefficient"]
    if "bias_check" in e:
        typer.echo(f"warning: the route's bias was not measured ({e['bias_check']}); the "
                   "estimate is uncorrected and its interval the fit's alone", err=True)
    if "window_s" in e:
        typer.echo(f"c_Tf = {e['estimate']:.4g} (95 %: {e['low']:.4g} … {e['high']:.4g}), "
                   f"{e['method']}, over {e['window_s'][0]:.3g}–{e['window_s'][1]:.3g} s")
    else:
        if "direct_route" in e:
            typer.echo(f"the direct route: {e['direct_route']}")
        if not e.get("matched", True):
            typer.echo("warning: no simulated drop matched the record's statistics; the "
                       "interval is the span of the c_Tf whose drops share its regime", err=True)
        below = " or less (the grid's start)" if e["open_below"] else ""
        above = " or more (the grid's end)" if e["open_above"] else ""
        typer.echo(f"c_Tf = {e['estimate']:.4g} (the simulations like the record: "
                   f"{e['low']:.4g}{below} … {e['high']:.4g}{above}), {e['method']}")
    if "health_margin" in out:
        m = out["health_margin"]
        if m.get("record_whirls_backward"):
            if not math.isfinite(m["backward_threshold"]):
                typer.echo("the record whirls backward, the machine's case nowhere up to "
                           "c_Tf = 10: the case does not describe the record")
            elif m["margin"] < 0.0:
                typer.echo(f"the record whirls backward: the machine does from c_Tf = "
                           f"{m['backward_threshold']:.4g}, {-m['margin']:.4g} below the "
                           "estimate")
            else:
                typer.echo(f"the record whirls backward; the machine's case from c_Tf = "
                           f"{m['backward_threshold']:.4g}, above the estimate (the band of "
                           "mixed outcomes, docs/model.md §7.4)")
        elif m.get("margin_low", m["margin"]) < 0.0 and not m.get("threshold_inside_interval"):
            at = "at or below" if m.get("threshold_open_below") else "from"
            typer.echo(f"warning: this drop whirled forward, but the machine's drops whirl "
                       f"backward {at} c_Tf = {m['backward_threshold']:.4g} "
                       f"({m['backward_share_at_threshold']:.0%} of "
                       f"{m['threshold_drops']} touchdowns there), below the estimate: its "
                       "c_Tf lies in the band of mixed outcomes (docs/model.md §7.4)", err=True)
        elif m.get("threshold_inside_interval"):
            typer.echo(f"warning: backward whirl from c_Tf = {m['backward_threshold']:.4g}, "
                       "inside the estimate's interval: no margin can be given", err=True)
        else:
            typer.echo(f"backward whirl from c_Tf = {m['backward_threshold']:.4g} (its onset over "
                       f"{m['threshold_drops']} touchdowns): margin "
                       f"{m['margin']:.4g} ({m['threshold_over_estimate']:.3g} × the estimate)")
    if output is not None:
        from ..runfile import atomic_write

        text = json.dumps(_json_ready(out), indent=2, allow_nan=False)
        atomic_write(output, lambda tmp: Path(tmp).write_text(text + "\n"))
        typer.echo(f"wrote {output}")
    if report is not None:
        from ..estimate_report import fitted_simulation, write_estimate_report
        from ..reconstruct import reconstruct_forces

        try:
            forces = reconstruct_forces(rec, cfg)
        except ValueError as exc:  # said in the report's place: the estimate stands
            typer.echo(f"warning: no contact forces in the report ({exc})", err=True)
            forces = None
        sim = fitted_simulation(rec, cfg, e["estimate"])
        write_estimate_report(report, out, rec, cfg, str(record), forces, sim)
        typer.echo(f"wrote {report}")


def _machine(case: Path | None, preset: str | None, what: str):
    """(the machine's Config, its [record] section's RecordSpec or None), exit 2 on bad input."""
    from ..casefile import ConfigError, read_case_file, split_study_sections
    from ..cases import build_config
    from ..record import read_record_spec

    spec = None
    try:
        if case is not None:
            data, _ = split_study_sections(read_case_file(case))
            spec = read_record_spec(case)
            cfg = build_config(data, preset=preset)
        elif preset is not None:
            cfg = build_config({}, preset=preset)
        else:
            fail(f"give the record's machine: --case MACHINE.toml or --preset NAME (its rotor "
                 f"and bearings are what {what} reads)")
    except ConfigError as exc:
        fail(str(exc))
    except ValueError as exc:  # a bad [record] section
        fail(f"[record]: {exc}")
    return cfg, spec


@app.command("forces")
def forces_command(
    record: RecordArg,
    case: CaseOption = None,
    preset: PresetOption = None,
    output: Annotated[Path, typer.Option("-o", "--output", help="the forces: .csv or .parquet "
                                         "(time, each station's normal force and its 1 σ)")] = ...,
    summary: Annotated[Path | None, typer.Option("--summary", help="the impacts' peaks and the "
                                                 "filter's calibration as JSON")] = None,
    plot: Annotated[Path | None, typer.Option("--plot", help="a figure (.png, .svg, .pdf) of the "
                                              "forces with their band")] = None,
    run: Annotated[Path | None, typer.Option("--run", help="a simulation's run file to overlay "
                                             "(e.g. the machine at the estimated c_Tf)")] = None,
    unbalance_phase_known: Annotated[bool, typer.Option(
        "--unbalance-phase-known", help="the case's unbalance phases hold against the "
        "tachometer's angle, with the case's initial_state.spin_angle_rad the angle at the "
        "record's first sample (a keyphasor, a balancing record): needed to tell a "
        "synchronous whirl's contact force from the unbalance")] = False,
) -> None:
    """Reconstruct each auxiliary bearing's contact normal force from a recorded touchdown's
    motion (F = M ẍ − the known forces, a Kalman smoother on the rotor's equations, calibrated
    on the machine's own case; docs/estimate.md), with its uncertainty band and each impact's
    peak."""
    from ..reconstruct import reconstruct_forces
    from ..record import read_record
    from ..runfile import atomic_write

    if output.suffix.lower() not in (".csv", ".parquet"):
        fail(f"--output = {str(output)!r}: the forces are written as .csv or .parquet")
    if summary is not None and summary.suffix.lower() != ".json":
        fail(f"--summary = {str(summary)!r}: the summary is written as .json")
    if plot is not None and plot.suffix.lower() not in (".png", ".svg", ".pdf"):
        fail(f"--plot = {str(plot)!r}: a figure is .png, .svg or .pdf")
    cfg, spec = _machine(case, preset, "the reconstruction")
    check_outputs([(output, "--output"), (summary, "--summary"), (plot, "--plot")],
                  [record, case, run])
    overlay = None
    try:
        rec = read_record(record, spec)
        out = reconstruct_forces(rec, cfg, unbalance_phase_known=unbalance_phase_known)
        if run is not None:
            from ..runfile import load_result

            overlay = load_result(run)
    except (ValueError, OSError) as exc:
        fail(str(exc))
    df = out.frame()
    if output.suffix.lower() == ".csv":
        atomic_write(output, lambda tmp: df.to_csv(tmp, index=False))
    else:
        atomic_write(output, lambda tmp: df.to_parquet(tmp, index=False))
    cal = out.meta["calibration"]
    typer.echo(f"filter q = {out.q:g} (calibrated on the case: impacts' peaks "
               f"{cal['peak_error_median']:+.1%} median, {cal['peak_error_rms']:.1%} RMS), "
               f"sensor noise {out.noise_m * 1e6:.3g} µm")
    for st, imp in out.impacts.items():
        if imp:
            top = max(imp, key=lambda i: i["peak_N"])
            typer.echo(f"{st}: {len(imp)} impacts, the largest {top['peak_N']:.4g} N "
                       f"± {top['peak_sd_N']:.2g} N at {top['peak_time_s']:.4g} s")
        else:
            typer.echo(f"{st}: no impact above 3 σ")
    for st, top in out.summary().get("support_force_max_N", {}).items():
        typer.echo(f"{st}: its support carries at most {top['peak_N']:.4g} N "
                   f"± {top['peak_sd_N']:.2g} N at {top['peak_time_s']:.4g} s (the housing "
                   "accelerometers and the contact force)")
    if supported := out.meta.get("whole_record_windows"):
        typer.echo(f"{', '.join(supported)}: on a support, its force is sought over the whole "
                   "record (where its bearing can touch is not known from the sensors)")
    typer.echo(f"wrote {output}")
    if summary is not None:
        text = json.dumps(_json_ready(out.summary()), indent=2, allow_nan=False)
        atomic_write(summary, lambda tmp: Path(tmp).write_text(text + "\n"))
        typer.echo(f"wrote {summary}")
    if plot is not None:
        from ..analysis.plots import forces_figure

        fig = forces_figure(out, overlay)
        atomic_write(plot, lambda tmp: fig.savefig(tmp, format=plot.suffix[1:], dpi=120))
        typer.echo(f"wrote {plot}")
