"""c_Tf from recorded touchdowns (``rotordrop.estimate``): on synthetic records of drops with a
known c_Tf in the forward regime, noise of 1-5 µm, 10-50 kHz and the touchdown state
perturbed, the direct route's estimate is within 10 % and its 95 % interval covers the truth
in at least 90 % of the records; a backward-whirl record is refused by the direct route; the
CLI writes the estimate."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import rotordrop as rd
from rotordrop.cli import app
from rotordrop.estimate import estimate
from rotordrop.record import synth_record, write_record

N_RECORDS = 20
KEY = "machine.stations.upper.bearing.friction_torque_coefficient"


def _record(i: int):
    rng = np.random.default_rng(700 + i)
    truth = float(rng.uniform(0.05, 0.33))  # forward whirl on sun2021 below about 0.35
    rate = float(rng.choice([10_000.0, 20_000.0, 50_000.0]))
    noise = float(rng.uniform(1e-6, 5e-6))
    cfg = rd.load_preset("sun2021").with_overrides({
        KEY: truth, "stop.t_end_s": 2.0, "output.rate_hz": 50_000.0,
        # the touchdown state perturbed: a lateral velocity and an offset at the drop
        "initial_state.vx_m_s": float(rng.uniform(-0.02, 0.02)),
        "initial_state.vy_m_s": float(rng.uniform(-0.02, 0.02)),
        "initial_state.x_m": float(rng.uniform(-5e-5, 5e-5)),
        "initial_state.spin_angle_rad": float(rng.uniform(0.0, 2 * np.pi))})
    res = rd.simulate(cfg)
    assert res.summary["whirl_direction"] == "forward", (truth, res.summary["whirl_direction"])
    rec = synth_record(res, rate, noise_m=noise, seed=i, quantum_m=1e-7,
                       spin_noise_rad_s=0.02)
    return truth, rec


@pytest.fixture(scope="module")
def estimates():
    machine = rd.load_preset("sun2021")  # the machine as known: its own c_Tf is not used
    out = []
    for i in range(N_RECORDS):
        truth, rec = _record(i)
        e = estimate(rec, machine, margin=False)["friction_torque_coefficient"]
        out.append((truth, e))
    return out


def test_direct_route_within_ten_percent_and_covering_the_truth(estimates):
    errors = [abs(e["estimate"] - truth) / truth for truth, e in estimates]
    covered = [e["low"] <= truth <= e["high"] for truth, e in estimates]
    assert max(errors) <= 0.10, errors
    assert sum(covered) >= 0.9 * len(covered), [(t, e["low"], e["high"]) for t, e in estimates]
    # and far better than the bound on these records (the numbers docs/estimate.md quotes)
    assert np.median(errors) < 0.01


def test_a_backward_whirl_record_is_refused_by_the_direct_route():
    # (route "auto" takes it to the simulation route instead: test_estimate_backward.py)
    cfg = rd.load_preset("sun2021").with_overrides({KEY: 2.0})
    rec = synth_record(rd.simulate(cfg), 10_000, noise_m=2e-6, seed=1)
    with pytest.raises(ValueError, match="forward whirl"):
        estimate(rec, rd.load_preset("sun2021"), margin=False, route="direct")


def test_the_cli_makes_a_record_and_estimates_from_it(tmp_path):
    runner = CliRunner()
    cfg = rd.load_preset("sun2021").with_overrides({KEY: 0.2, "stop.t_end_s": 1.5,
                                                    "output.rate_hz": 20_000.0})
    run = rd.save_result(rd.simulate(cfg), tmp_path / "run.nc")
    rec = tmp_path / "rec.parquet"
    r = runner.invoke(app, ["synth-record", str(run), "-o", str(rec), "--rate", "20 kHz",
                            "--noise", "2 um", "--seed", "5"])
    assert r.exit_code == 0, r.output
    out = tmp_path / "est.json"
    r = runner.invoke(app, ["estimate", str(rec), "--preset", "sun2021", "-o", str(out)])
    assert r.exit_code == 0, r.output
    e = json.loads(out.read_text())
    assert abs(e["friction_torque_coefficient"]["estimate"] - 0.2) < 0.01
    m = e["health_margin"]
    assert m["backward_threshold"] > 0.35 and m["margin"] > 0.0
    assert "c_Tf = 0.2" in r.output and "backward whirl from c_Tf" in r.output
    # Bad options: exit 2, nothing written.
    bad = tmp_path / "bad.csv"
    r = runner.invoke(app, ["synth-record", str(run), "-o", str(bad), "--rate", "20 m"])
    assert r.exit_code == 2 and "--rate" in r.output and not bad.exists()
    r = runner.invoke(app, ["synth-record", str(run), "-o", str(bad), "--rate", "1 MHz"])
    assert r.exit_code == 2 and "output rate" in r.output and not bad.exists()
    r = runner.invoke(app, ["estimate", str(rec), "--preset", "sun2021", "-o",
                            str(tmp_path / "e.txt")])
    assert r.exit_code == 2 and ".json" in r.output


def test_a_record_file_written_then_read_gives_the_same_estimate(tmp_path):
    _, rec = _record(0)
    machine = rd.load_preset("sun2021")
    a = estimate(rec, machine, margin=False, correct_bias=False)
    from rotordrop.record import read_record

    b = estimate(read_record(write_record(rec, tmp_path / "r.parquet")), machine, margin=False,
                 correct_bias=False)
    assert a["friction_torque_coefficient"]["estimate"] == b["friction_torque_coefficient"][
        "estimate"]


def test_the_example_record_gives_its_example_estimate():
    from pathlib import Path

    from rotordrop.casefile import read_case_file, split_study_sections
    from rotordrop.cases import build_config
    from rotordrop.record import RecordSpec, read_record

    ex = Path(__file__).resolve().parents[2] / "examples"
    data, study = split_study_sections(read_case_file(ex / "record_machine.toml"))
    rec = read_record(ex / "record_sun2021_ctf0.2.parquet", RecordSpec(**study["record"]))
    got = estimate(rec, build_config(data))
    want = json.loads((ex / "record_sun2021_ctf0.2.estimate.json").read_text())
    # The record's own numbers are arithmetic on the record: to round-off.
    for part, key in (("friction_torque_coefficient", "raw_estimate"),
                      ("friction_torque_coefficient", "deceleration_rad_s2")):
        assert got[part][key] == pytest.approx(want[part][key], rel=1e-12), (part, key)
    # The backward onset is a grid point placed by chaotic drops (the first of 8 touchdowns
    # to whirl backward): within a grid step of the stored one.
    thr, stored = got["health_margin"]["backward_threshold"], want["health_margin"][
        "backward_threshold"]
    assert stored / 1.08 * (1 - 1e-9) <= thr <= stored * 1.08 * (1 + 1e-9)
    # The bias comes from simulated drops, whose last bits move with the platform's libraries
    # and which amplify them (a drop is chaotic): measured 1e-4 of the bias, 4e-6 of the
    # estimate, between two installs a week apart, against an interval of ±5e-3.
    for key in ("estimate", "low", "high"):
        assert got["friction_torque_coefficient"][key] == pytest.approx(
            want["friction_torque_coefficient"][key], rel=1e-4), key
    assert abs(got["friction_torque_coefficient"]["estimate"] - 0.2) < 0.002  # the truth


def test_a_model_b_record_is_estimated_where_its_outcome_flips_with_the_start():
    # sun2021_b at c_Tf = 0.05 whirls forward from this start and backward from the case's own
    # at 0.048: the bias check looks beside the estimate and still measures the bias.
    b = rd.load_preset("sun2021_b")
    cfg = b.with_overrides({KEY: 0.05, "stop.t_end_s": 2.0, "output.rate_hz": 20_000.0,
                            "stop.stop_on_backward_whirl": False, "initial_state.vx_m_s": 0.01})
    rec = synth_record(rd.simulate(cfg), 20_000, noise_m=2e-6, seed=1, spin_noise_rad_s=0.02)
    e = estimate(rec, b, margin=False)["friction_torque_coefficient"]
    assert "bias_check" not in e
    assert e["low"] <= 0.05 <= e["high"] and abs(e["estimate"] - 0.05) < 0.001
    # The weight-carrying station's radial load with its axial deflection (the simulation's
    # upper-AB normal force in the window is about 7850 N).
    assert e["loads_N"]["upper"][0] == pytest.approx(7850.0, rel=0.01)


def test_the_cli_refuses_a_missing_machine_or_run_and_writes_plain_json(tmp_path):
    from rotordrop.cli.estimate import _json_ready

    runner = CliRunner()
    rec = tmp_path / "r.csv"
    r = runner.invoke(app, ["estimate", str(rec)])
    assert r.exit_code == 2 and "--case" in r.output
    r = runner.invoke(app, ["synth-record", str(tmp_path / "missing.nc"), "-o", str(rec)])
    assert r.exit_code == 2 and not rec.exists()
    assert json.dumps(_json_ready({"a": float("inf"), "b": [1.0, float("nan")]}),
                      allow_nan=False) == '{"a": null, "b": [1.0, null]}'


@pytest.mark.parametrize(("made_by", "estimated_with"), [("rigid_5dof", "rigid_3dof"),
                                                          ("rigid_3dof", "rigid_5dof")])
def test_a_record_of_the_other_model_is_estimated_as_well(made_by, estimated_with):
    # Model mismatch (docs/estimate.md): sun2021's machine with its centre of mass free (model
    # B) or held (model A) makes the record, the other model estimates it. Measured over four
    # records each way: within 0.3 % of the truth, every interval covering it.
    a = rd.load_preset("sun2021")
    model = {"rigid_3dof": a, "rigid_5dof": a.with_overrides({"machine.model": "rigid_5dof"})}
    for i, truth in enumerate((0.08, 0.3)):
        rng = np.random.default_rng(900 + 3 * i)
        cfg = model[made_by].with_overrides({
            KEY: truth, "stop.t_end_s": 2.0, "output.rate_hz": 20_000.0,
            "initial_state.x_m": float(rng.uniform(-5e-5, 5e-5))})
        res = rd.simulate(cfg)
        assert res.summary["whirl_direction"] == "forward"
        rec = synth_record(res, 20_000.0, noise_m=2e-6, seed=i, quantum_m=1e-7,
                           spin_noise_rad_s=0.02)
        e = estimate(rec, model[estimated_with], margin=False)["friction_torque_coefficient"]
        assert abs(e["estimate"] - truth) <= 0.01 * truth, (truth, e["estimate"])
        assert e["low"] <= truth <= e["high"]
