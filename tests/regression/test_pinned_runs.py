"""Short pinned runs (50 ms after the drop) and their derived metrics; cost pinned too."""

import json

import numpy as np
import pytest

import rotordrop as rd

from .pinned import CASES, COST_KEYS, DATA, FLOAT_KEYS, INT_KEYS, PRE_SPIN_FRAME, run


@pytest.mark.parametrize("name", sorted(CASES))
def test_pinned_summary(name):
    ref = json.loads((DATA / f"{name}.json").read_text())
    got = run(name)
    assert got["termination"] == ref["termination"]
    for k in FLOAT_KEYS:
        assert got[k] == pytest.approx(ref[k], rel=1e-6, abs=1e-12), k
    for k in INT_KEYS:
        assert got[k] == ref[k], k
    # A change in step control must show up (scipy pins nfev the same way), within 2 %.
    for k in COST_KEYS:
        assert got[k] == pytest.approx(ref[k], rel=0.02, abs=2), k


# How close the former numbers are held: the forward drop's to 1e-8 (seen: 6e-11), the c_Tf = 2
# drop's to 1e-3 (seen: 4e-4, its final axial position mid-bounce; its peak force 4e-5): its
# bounces amplify the step sizes' rounding-level differences, as any bounce count does.
PRE_SPIN_FRAME_REL = {"sun2021_50ms": 1e-8, "sun2021_ctf2_50ms": 1e-3}


@pytest.mark.parametrize("name", sorted(CASES))
def test_the_pre_spin_frame_policy_gives_the_former_numbers(name):
    """``*_pre_spin_frame.json`` were written by the integrator before the spin frame (24626bf).
    The inertial frame with the caps of that time steps as it did; the right-hand side's
    arithmetic has been reordered since (fewer divisions on its longest chain, exp/log for pow
    and cbrt), which moves the numbers by rounding, and the bounces' step control amplifies it."""
    ref = json.loads((DATA / f"{name}_pre_spin_frame.json").read_text())
    got = run(name, PRE_SPIN_FRAME)
    assert got["termination"] == ref["termination"]
    for k in FLOAT_KEYS:
        assert got[k] == pytest.approx(ref[k], rel=PRE_SPIN_FRAME_REL[name], abs=1e-15), k
    for k in INT_KEYS:
        assert got[k] == ref[k], k
    assert got["n_steps_accepted"] == pytest.approx(ref["n_steps_accepted"], rel=0.01)
    assert got["n_events"] == ref["n_events"]


def test_summary_converges_when_rtol_is_divided_by_ten():
    """0.5 s touchdown at c_Tf = 0.1: the converging metrics move by < 1 % at rtol/10.

    The instantaneous axial position and the number of contact onsets at a fixed end time are
    not among them: during axial bouncing they depend on round-off like any chaotic state.
    """
    base = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.5})
    a = rd.simulate(base).summary
    b = rd.simulate(base.with_overrides({"solver.rtol": 1e-7})).summary
    for k in ("max_normal_force_N", "max_radial_deflection_m", "first_radial_contact_s",
              "first_axial_contact_s", "final_spin_speed_rad_s", "final_inner_ring_speed_rad_s"):
        assert a[k] == pytest.approx(b[k], rel=0.01), k


@pytest.mark.parametrize(("ctf", "termination"), [(0.1, "completed"), (2.0, "backward_whirl")])
def test_full_paper_cases_finish_with_the_physical_termination(paper_runs, ctf, termination):
    res = paper_runs[ctf]
    assert res.termination == termination
    assert res.stats["t_reached_s"] == pytest.approx(20.0 if ctf < 1 else 0.5)
    for name, var in res.dataset.data_vars.items():
        if var.dims == ("time",):
            assert np.all(np.isfinite(var.values)), name
    # The contact log: finite, but for the end of a contact still open when the run ended
    # (at most one per channel, the channel's last).
    log = res.dataset
    open_ = ~np.isfinite(log["contact_end_time"].values)
    ch = log["contact_channel"].values
    assert all(np.flatnonzero(ch == c)[-1] == i for c, i in zip(ch[open_], np.flatnonzero(open_),
                                                                  strict=True))
    for name in ("contact_onset_time", "contact_peak_force", "contact_peak_time"):
        assert np.all(np.isfinite(log[name].values)), name
    s = res.summary
    assert all(np.isfinite(s[k]) for k in ("max_normal_force_N", "final_spin_speed_rad_s"))
    if ctf < 1:
        # Forward co-rotation at the end: whirl ≈ spin ≈ ring speed, F_n ≈ 0.48 kN.
        end = res.dataset.sel(time=slice(19.95, 20.0))
        assert float(end.whirl_speed.mean()) == pytest.approx(float(end.spin_speed.mean()), rel=2e-3)
        assert float(end.normal_force.mean()) == pytest.approx(480, rel=0.03)
    else:
        assert s["max_normal_force_N"] > 800e3
        assert s["max_radial_deflection_m"] > 0.3e-3


def test_paper_cases_classified(paper_runs):
    """c_Tf = 0.1: forward with a finite transition time; c_Tf = 2: backward, stopped at 0.5 s."""
    fwd = paper_runs[0.1].summary
    assert fwd["whirl_direction"] == "forward"
    assert 0.0 < fwd["transition_time_s"] < 1.0
    assert fwd["transition_time_sliding_s"] == pytest.approx(fwd["transition_time_s"], abs=0.05)
    assert fwd["whirl_speed_steady_mean_rad_s"] == pytest.approx(521.0, rel=0.01)
    f0, f1, f2 = fwd["max_normal_force_by_window_N"]
    assert f0 > 10 * f1 and f1 == pytest.approx(480, rel=0.05) and f2 == pytest.approx(480, rel=0.05)
    assert not fwd["exceeds_rated_dynamic_load"]
    assert fwd["force_windows_s"] == [[0.0, 0.5], [0.5, 5.0], [5.0, 20.0]]
    bwd = paper_runs[2.0].summary
    assert bwd["whirl_direction"] == "backward" and bwd["termination"] == "backward_whirl"
    assert bwd["t_end_s"] == pytest.approx(0.5)
    assert np.isnan(bwd["transition_time_s"]) and np.isnan(bwd["whirl_speed_steady_mean_rad_s"])
    assert bwd["whirl_speed_final_rad_s"] < -2 * 523.6
    assert bwd["max_normal_force_by_window_N"][0] > 800e3
    assert np.all(np.isnan(bwd["max_normal_force_by_window_N"][1:]))
    assert bwd["exceeds_rated_dynamic_load"] and bwd["exceeds_rated_static_load"]
    # Paper claim 6: fewer bounces and a higher steady axial position for c_Tf = 2.
    assert bwd["n_axial_bounces"] < fwd["n_axial_bounces"]
    assert bwd["steady_axial_position_m"] > fwd["steady_axial_position_m"]
