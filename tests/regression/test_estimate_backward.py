"""The simulation route of the c_Tf estimate (``rotordrop.estimate_sbi``, docs/estimate.md):
records in backward whirl, which the direct route cannot read, give an interval above the
machine's backward threshold; a forward record's interval covers its truth."""

from __future__ import annotations

import pytest

import rotordrop as rd
from rotordrop.estimate import backward_threshold, estimate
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
    # the threshold is searched from the grid's base, not from the interval's top
    assert m["backward_threshold"] == backward_threshold(machine, start=0.01)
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
    """The health margin's threshold: the smallest grid c_Tf at which one of 8 touchdowns
    (the case's own and 7 perturbed) whirls backward, none of them at the grid point below;
    never above the case's own start's alone (more touchdowns only find the band of mixed
    outcomes sooner)."""
    from rotordrop.estimate import THRESHOLD_STEP, backward_onset
    from rotordrop.estimate_sbi import perturbed_touchdowns

    onset = backward_onset(machine)
    alone = backward_onset(machine, n_drops=1)
    assert onset.threshold <= alone.threshold and alone.backward_share == 1.0
    assert 0.0 < onset.backward_share <= 1.0 and not onset.open_below
    assert onset.last_all_forward == pytest.approx(onset.threshold / THRESHOLD_STEP)
    base = machine.with_overrides({"stop.t_end_s": machine.stop.whirl_check_time_s,
                                   "stop.stop_on_backward_whirl": False})
    below = [rd.simulate(base.with_overrides({**o, CTF: onset.last_all_forward})).summary[
        "whirl_direction"] for o in [{}, *perturbed_touchdowns(machine, 7)]]
    assert "backward" not in below


def test_a_machine_backward_at_the_grids_start_says_its_onset_is_unplaced():
    """sun2021_b's lower station rubs backward from its own start at c_Tf = 0.01: the onset
    lies there or below, and says so."""
    from rotordrop.estimate import backward_onset

    onset = backward_onset(rd.load_preset("sun2021_b"), n_drops=1)
    assert onset.threshold == pytest.approx(0.01) and onset.open_below
    assert onset.as_dict()["threshold_open_below"]


def test_a_backward_records_interval_starts_no_lower_than_the_onset():
    """The pair of grid points that spans a backward record's statistics may straddle the
    onset: below it no touchdown whirls backward, so the interval is raised to it, and its
    estimate to the likeliest grid point left."""
    from rotordrop.estimate import _raise_low

    e = {"grid": [0.2, 0.3, 0.45, 0.675], "synthetic_log_likelihood": [0.0, -1.0, -3.0, -2.0],
         "estimate": 0.2, "low": 0.2, "high": 0.675, "open_below": True, "method": "simulation"}
    _raise_low(e, 0.37)
    assert e["low"] == 0.37 and e["low_before_onset"] == 0.2 and not e["open_below"]
    assert e["estimate"] == 0.675 and "onset" in e["method"]
