"""Each station's variables, metrics and contact-log rows belong to that station, over randomised
drops of model B with both ABs (unequal clearances, friction, ring torque and lever arms), so a
station mixed up anywhere between the kernel's slots, the run file's ``station`` dimension and
the summary is caught.

The contact log is the kernel's own record (channels wired to each AB's flag and force); the
station variables come through the output table; the metrics through ``station_metrics``. They
are three independent routes to the same facts."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotordrop as rd
from rotordrop.analysis.metrics import WHIRL_SEVERITY
from rotordrop.config import stations
from rotordrop.models.common.layout import CONTACT_CHANNELS

# The contact-log channel of each station's radial contact.
RADIAL_CHANNEL = {"upper": CONTACT_CHANNELS.index("radial"),
                  "lower": CONTACT_CHANNELS.index("radial_lower")}


def _random_b_drops(n=6, seed=20261216):
    rng = np.random.default_rng(seed)
    base = rd.load_preset("sun2021_b")
    c = base.machine.stations[0].radial_clearance_m
    for _ in range(n):
        yield base.with_overrides({
            "stop.t_end_s": 0.08,
            "lower_bearing.radial_clearance_m": float(c * rng.uniform(0.7, 1.3)),
            "lower_bearing.friction_coefficient": float(rng.uniform(0.05, 0.2)),
            "rotor.lower_bearing_distance_m": float(base.machine.stations[0].height_m
                                                    * rng.uniform(0.6, 1.4)),
            "auxiliary_bearing.friction_torque_coefficient": float(rng.uniform(0.1, 2.0)),
            "initial_state.x_m": float(rng.normal(0.0, 1e-5)),
            "initial_state.tilt_x_rad": float(rng.normal(0.0, 2e-5)),
        })


@pytest.mark.parametrize("cfg", list(_random_b_drops()), ids=lambda c: "drop")
def test_every_station_owns_its_variables_metrics_and_log(cfg):
    res = rd.simulate(cfg)
    s, ds = res.summary, res.dataset
    assert res.is_valid, s["invalid_reasons"]
    assert list(ds["station"].values) == ["upper", "lower"]
    ch = ds["contact_channel"].values
    onset = ds["contact_onset_time"].values
    peak = ds["contact_peak_force"].values
    for name in ("upper", "lower"):
        mine = ch == RADIAL_CHANNEL[name]
        n = int(s[f"{name}_n_radial_contacts"])
        # Counts against the log (a contact that opens and closes within a step is logged too).
        assert n == int(np.count_nonzero(mine)), name
        if n == 0:
            assert math.isnan(s[f"{name}_first_radial_contact_s"])
            continue
        assert s[f"{name}_first_radial_contact_s"] == pytest.approx(onset[mine].min(), abs=1e-12)
        # The station's largest force is its own largest logged impact (both located on the
        # dense output), and its peak-hold column holds it.
        f_max = s[f"{name}_max_normal_force_N"]
        assert f_max == pytest.approx(peak[mine].max(), rel=1e-9)
        # ... and the windowed maxima and the ball load of station_metrics are its own too.
        assert np.nanmax(s[f"{name}_max_normal_force_by_window_N"]) == pytest.approx(f_max,
                                                                                   rel=1e-9)
        assert s[f"{name}_max_ball_load_N"] == pytest.approx(
            ds["contact_peak_ball_load"].values[mine].max(), rel=1e-6)
        assert float(ds["normal_force_peak"].sel(station=name).max()) == pytest.approx(
            f_max, rel=1e-9)
        # Deflection and clearance of this station, not the other's.
        st = next(x for x in stations(cfg) if x.name == name)
        r = np.hypot(ds["x"].sel(station=name).values, ds["y"].sel(station=name).values)
        defl = ds["radial_deflection"].sel(station=name).values
        np.testing.assert_allclose(defl, np.maximum(r - st.clearance_m, 0.0), rtol=0, atol=1e-12)
    # The first station's metrics are the bare keys; the rotor's verdict is the worst station's.
    for key in ("max_normal_force_by_window_N", "max_ball_load_N", "transition_time_s",
                "max_radial_deflection_m", "n_radial_contacts", "first_out_of_validity_s"):
        a, b = s[key], s[f"upper_{key}"]
        assert a == b or (a != a and b != b), key
    worst = min((s["upper_whirl_direction"], s["lower_whirl_direction"]), key=WHIRL_SEVERITY.index)
    assert s["whirl_direction"] == worst


def test_a_lost_lower_contact_flag_is_caught_at_the_lower_station():
    """The contact-state check of a station after the first: one sample of the lower AB's flag
    set off while it penetrates is named for that station, and the upper AB stays clean."""
    from rotordrop.analysis.contact_state import contact_state_violations

    cfg = next(_random_b_drops(1))
    ds = rd.simulate(cfg).dataset.load()
    low = ds["radial_deflection"].sel(station="lower").values
    i = int(np.argmax(low))
    assert low[i] > 1e-3 * next(s for s in stations(cfg) if s.name == "lower").clearance_m
    assert contact_state_violations(ds, cfg)["radial_off_penetrating_at_lower"] == 0
    ds["radial_contact"].values[i, 1] = 0
    bad = contact_state_violations(ds, cfg)
    assert bad["radial_off_penetrating_at_lower"] == 1
    assert bad["radial_off_penetrating"] == 0


def test_tables_show_a_one_station_machine_once_and_every_station_of_two():
    from rotordrop.analysis.summary import shown_summary

    a = rd.simulate(rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.02}))
    assert a.summary["upper_max_normal_force_N"] == a.summary["max_normal_force_N"]
    shown = shown_summary(a.summary, a.config)
    assert "max_normal_force_N" in shown and not any(k.startswith("upper_") for k in shown)
    b = rd.simulate(rd.load_preset("sun2021_b").with_overrides({"stop.t_end_s": 0.02}))
    assert shown_summary(b.summary, b.config) == b.summary
