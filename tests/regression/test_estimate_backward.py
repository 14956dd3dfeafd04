"""The simulation route of the c_Tf estimate (``rotordrop.estimate_sbi``, docs/estimate.md):
records in backward whirl, which the direct route cannot read, give an interval above the
machine's backward threshold; a forward record's interval covers its truth."""

from __future__ import annotations

import pytest

import rotordrop as rd
from rotordrop.estimate import estimate
from rotordrop.record import synth_record

CTF = "machine.stations.upper.bearing.friction_torque_coefficient"


def _record(cfg, ctf: float, seed: int, x0: float, phase: float):
    truth = rd.simulate(cfg.with_overrides({CTF: ctf, "stop.t_end_s": 0.6,
                                            "stop.stop_on_backward_whirl": False,
                                            "initial_state.x_m": x0,
                                            "machine.rotor.unbalance_phase_rad": phase}))
    return synth_record(truth, 10_000.0, 2e-6, seed=seed, quantum_m=1e-7,
                        spin_noise_rad_s=0.02)


@pytest.fixture(scope="module")
def machine():
    return rd.load_preset("sun2021")


@pytest.mark.parametrize(("ctf", "seed", "x0", "phase"), [(1.0, 1, 1.5e-5, 2.0),
                                                          (2.0, 2, -1e-5, 4.0)])
def test_a_backward_record_lies_above_the_backward_threshold(machine, ctf, seed, x0, phase):
    out = estimate(_record(machine, ctf, seed, x0, phase), machine)
    e, m = out["friction_torque_coefficient"], out["health_margin"]
    assert e["method"].startswith("simulation")
    assert e["direct_route"].startswith("not applicable")
    threshold = m["backward_threshold"]
    assert m["record_whirls_backward"] and not m["threshold_inside_interval"]
    assert e["low"] >= threshold, (e["low"], threshold)
    assert e["low"] <= ctf <= e["high"]
    assert m["margin"] == pytest.approx(threshold - e["estimate"]) and m["margin"] < 0.0
    assert ("margin_low" in m) != e["open_above"]  # an open end is no bound


def test_the_simulation_route_covers_a_forward_records_truth(machine):
    out = estimate(_record(machine, 0.2, 3, 1e-5, 1.0), machine, route="simulation")
    e, m = out["friction_torque_coefficient"], out["health_margin"]
    assert e["low"] <= 0.2 <= e["high"]
    assert not m["threshold_inside_interval"] and m["margin_low"] > 0.0


def test_the_backward_example_record_gives_its_example_estimate(machine):
    import json
    from pathlib import Path

    from rotordrop.casefile import read_case_file, split_study_sections
    from rotordrop.cases import build_config
    from rotordrop.record import RecordSpec, read_record

    ex = Path(__file__).resolve().parents[2] / "examples"
    data, study = split_study_sections(read_case_file(ex / "record_machine.toml"))
    rec = read_record(ex / "record_sun2021_ctf1.0_backward.parquet", RecordSpec(**study["record"]))
    got = estimate(rec, build_config(data))
    want = json.loads((ex / "record_sun2021_ctf1.0_backward.estimate.json").read_text())
    e, w = got["friction_torque_coefficient"], want["friction_torque_coefficient"]
    # the statistics are arithmetic on the record; the interval's ends are grid points
    for key, v in w["record_statistics"].items():
        assert e["record_statistics"][key] == pytest.approx(v, rel=1e-12, abs=1e-15), key
    # the interval's ends are grid points, placed by chaotic drops: within a grid step of the
    # stored ones (a platform's last bits may move a drop across a boundary)
    for key in ("low", "high"):
        assert w[key] / 1.5 * (1 - 1e-9) <= e[key] <= w[key] * 1.5 * (1 + 1e-9), key
    assert e["low"] <= 1.0 <= e["high"]
    assert e["low"] >= got["health_margin"]["backward_threshold"]


def test_the_backward_onset_is_the_first_c_tf_any_touchdown_whirls_backward(machine):
    """The health margin's threshold: the first grid c_Tf at which one of 8 touchdowns (the
    case's own and 7 perturbed) whirls backward. The stride walk's answer checked against
    every grid point from 0.1 up, each with all 8 touchdowns: none the walk looks at below it
    whirls backward (every stride's end, and the last stride point by point), so what it cannot
    see lies strictly inside an earlier stride whose ends are forward, as its docstring says;
    at the onset, the share the onset says."""
    import math

    from rotordrop.estimate import (
        THRESHOLD_BASE,
        THRESHOLD_STEP,
        THRESHOLD_STRIDE,
        _grid_index,
        backward_onset,
    )
    from rotordrop.estimate_sbi import perturbed_touchdowns

    onset = backward_onset(machine)
    assert math.isfinite(onset.threshold) and not onset.open_below
    base = machine.with_overrides({"stop.t_end_s": machine.stop.whirl_check_time_s,
                                   "stop.stop_on_backward_whirl": False})
    starts = [{}, *perturbed_touchdowns(machine, 7)]

    def share(ctf: float) -> float:
        return sum(rd.simulate(base.with_overrides({**o, CTF: ctf})).summary[
            "whirl_direction"] == "backward" for o in starts) / len(starts)

    k_onset = round(math.log(onset.threshold / THRESHOLD_BASE) / math.log(THRESHOLD_STEP))
    k_from = math.ceil(math.log(0.1 / THRESHOLD_BASE) / math.log(THRESHOLD_STEP))
    below = {k: share(THRESHOLD_BASE * THRESHOLD_STEP ** k) for k in range(k_from, k_onset)}
    assert below
    # The walk's points: every stride's end from its first point k0 on, then every point of the
    # last stride, the one that ends past the onset.
    k0 = _grid_index(THRESHOLD_BASE)
    last_end = k0 + (k_onset - 1 - k0) // THRESHOLD_STRIDE * THRESHOLD_STRIDE
    for k, b in below.items():
        seen_by_walk = (k - k0) % THRESHOLD_STRIDE == 0 or k > last_end
        assert b == 0.0 or not seen_by_walk, (k, below)
    assert share(onset.threshold) == onset.backward_share > 0.0


def test_a_machine_backward_at_the_searchs_start_says_its_onset_is_unplaced():
    """sun2021_b's lower station rubs backward from its own start at its own c_Tf, 0.1: a
    search begun there finds its first point backward, and says that the onset lies there or
    below. (From 0.01 it finds 0.0159: a single drop's outcome at 0.01-0.015 turns on the
    integrator's rounding, and the test would with it.)"""
    from rotordrop.estimate import backward_onset

    case = rd.load_preset("sun2021_b")
    assert case.machine.stations[0].bearing.ctf == 0.1
    onset = backward_onset(case, start=0.1, n_drops=1)
    assert onset.threshold == pytest.approx(0.01 * 1.08 ** 30) and onset.threshold >= 0.1
    assert onset.open_below and onset.as_dict()["threshold_open_below"]


def test_a_forward_record_below_an_open_interval_gets_its_warning(monkeypatch, tmp_path):
    """The CLI's lines for a forward record whose machine whirls backward below the estimate,
    on an interval open above (no margin_low there): a warning, the estimate still written."""
    import json

    from typer.testing import CliRunner

    import rotordrop.estimate as est
    from rotordrop.cli import app

    fake = {"friction_torque_coefficient": {
        "estimate": 0.5, "low": 0.45, "high": 8.8, "method": "simulation", "open_above": True,
        "open_below": False, "matched": True},
        "record": {"samples": 10, "rate_hz": 1e4, "duration_s": 0.1, "source": "x"},
        "health_margin": {"backward_threshold": 0.01, "backward_share_at_threshold": 0.125,
                          "threshold_drops": 8, "threshold_open_below": True, "margin": -0.49,
                          "threshold_over_estimate": 0.02, "record_whirls_backward": False,
                          "threshold_inside_interval": False}}
    monkeypatch.setattr(est, "estimate", lambda *a, **k: fake)
    out = tmp_path / "e.json"
    r = CliRunner().invoke(app, ["estimate", "examples/record_sun2021_ctf0.2.parquet", "--case",
                                 "examples/record_machine.toml", "-o", str(out)])
    assert r.exit_code == 0, r.output
    assert "this drop whirled forward" in r.output and "at or below c_Tf = 0.01" in r.output
    assert json.loads(out.read_text())["health_margin"]["margin"] == -0.49
