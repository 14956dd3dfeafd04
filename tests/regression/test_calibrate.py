"""Calibration recovers known parameters from their own metrics; the CLI writes a rerunnable case."""

from pathlib import Path

import pytest
from typer.testing import CliRunner

import rotordrop as rd
from rotordrop.calibrate import Parameter, Target, calibrate, read_spec
from rotordrop.casefile import ConfigError
from rotordrop.cli import app

CTF = {"auxiliary_bearing.friction_torque_coefficient": 0.1}


def test_recovers_unbalance_and_damping(preset):
    base = preset.with_overrides({"stop.t_end_s": 0.03})
    truth = rd.simulate(base.with_overrides({"rotor.unbalance_kg_m": 2.2e-3,
                                             "damping.coefficient_s": 1.5e-5})).summary
    targets = [Target("max_normal_force_early_N", truth["max_normal_force_early_N"], 50.0, CTF),
               Target("first_radial_contact_s", truth["first_radial_contact_s"], 1e-6, CTF)]
    params = [Parameter("rotor.unbalance_kg_m", 5e-4, 5e-3),
              Parameter("damping.coefficient_s", 0.25e-5, 2.5e-5)]
    res = calibrate(base, targets, params, n_coarse=8, maxiter=20, seed=1, executor="serial")
    assert res.values["rotor.unbalance_kg_m"] == pytest.approx(2.2e-3, rel=0.01)
    assert res.values["damping.coefficient_s"] == pytest.approx(1.5e-5, rel=0.05)
    assert res.loss < 1.0  # the sampled peak force carries ~0.1 % step-sequence noise
    assert len(res.history) >= 8 and res.n_runs >= 16
    assert res.config.machine.rotor.unbalance_kg_m == res.values["rotor.unbalance_kg_m"]


def test_cli_writes_a_case_that_reruns(tmp_path):
    out = tmp_path / "cal.toml"
    r = CliRunner().invoke(app, ["calibrate", "examples/calibrate_first_impact.toml", "-o", str(out),
                                 "--coarse", "8", "--maxiter", "10"])
    assert r.exit_code == 0, r.output
    cfg = rd.load_config(out)
    assert cfg.machine.rotor.unbalance_kg_m == pytest.approx(2.2e-3, rel=0.02)
    # Named after the output file, never after a shipped preset (whose provenance it would cite).
    assert cfg.stop.t_end_s == 0.05 and cfg.parameter_set == "cal"
    text = out.read_text()
    assert "calibrated within [0.0005, 0.005]" in text and "target 12606.5" in text


@pytest.mark.parametrize("section, fragment", [
    ({}, "[calibrate] section"),
    ({"calibrate": {"parameters": {"rotor.unbalance_kg_m": [1e-3]}}}, "[low, high]"),
    ({"calibrate": {"parameters": {"rotor.unbalance_kg_m": [2e-3, 1e-3]}}}, "low < high"),
    ({"calibrate": {"parameters": {"rotor.unbalance_kg_m": ["a", 1e-3]}}}, "two numbers"),
    ({"calibrate": {"parameters": {"rotor.unbalance_kg_m": [1e-3, 2e-3]}}}, "at least one target"),
    ({"calibrate": {"parameters": {"rotor.unbalance_kg_m": [1e-3, 2e-3]},
                    "targets": [{"metric": "x", "value": 1.0, "scale": 0.0}]}}, "must be > 0"),
])
def test_bad_specs(section, fragment):
    with pytest.raises(ConfigError, match=fragment.replace("[", r"\[").replace("]", r"\]")):
        read_spec(section)


def test_cli_rejects_unknown_parameter(tmp_path):
    text = Path("examples/calibrate_first_impact.toml").read_text().replace(
        '"machine.rotor.unbalance_kg_m" = [5e-4, 5e-3]', '"machine.rotor.unbalnce_kg_m" = [5e-4, 5e-3]')
    p = tmp_path / "bad.toml"
    p.write_text(text)
    r = CliRunner().invoke(app, ["calibrate", str(p), "-o", str(tmp_path / "o.toml")])
    assert r.exit_code == 2 and "machine.rotor.unbalnce_kg_m" in r.output
    assert not (tmp_path / "o.toml").exists()


def _spec_variant(tmp_path, old, new):
    text = Path("examples/calibrate_first_impact.toml").read_text()
    assert old in text
    p = tmp_path / "spec.toml"
    p.write_text(text.replace(old, new))
    return p


def test_cli_rejects_unknown_metric_before_any_run(tmp_path):
    import re

    text = Path("examples/calibrate_first_impact.toml").read_text()
    metric = re.search(r'metric = "([^"]+)"', text).group(1)
    p = _spec_variant(tmp_path, f'metric = "{metric}"', 'metric = "no_such_metric"')
    r = CliRunner().invoke(app, ["calibrate", str(p), "-o", str(tmp_path / "o.toml")])
    assert r.exit_code == 2 and "no_such_metric" in r.output and "allowed" in r.output
    assert not (tmp_path / "o.toml").exists()


def test_cli_rejects_inverted_bounds(tmp_path):
    p = _spec_variant(tmp_path, '"machine.rotor.unbalance_kg_m" = [5e-4, 5e-3]',
                      '"machine.rotor.unbalance_kg_m" = [5e-3, 5e-4]')
    r = CliRunner().invoke(app, ["calibrate", str(p), "-o", str(tmp_path / "o.toml")])
    assert r.exit_code == 2 and "low < high" in r.output
    assert "internal error" not in r.output


def test_calibrated_set_never_takes_a_shipped_preset_name():
    from rotordrop.calibrate import calibrated_set_name

    assert calibrated_set_name("out/sun2021_calibrated.toml", "sun2021") == \
        "sun2021_calibrated_recalibrated"
    assert calibrated_set_name("mine.toml", "sun2021") == "mine"
