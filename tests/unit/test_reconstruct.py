"""Contact forces from a recorded touchdown (``rotordrop.reconstruct``, docs/estimate.md):
the smoother's forces against the simulated ones, their band, the calibration, sensor planes
away from the stations, the CLI and the refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

import rotordrop as rd
from rotordrop.cli import app
from rotordrop.reconstruct import _planes_at, peak_errors, reconstruct_forces
from rotordrop.record import Record, station_planes, synth_record, write_record

PERTURBED = {"initial_state.x_m": 3e-5, "initial_state.vy_m_s": 0.01,
             "initial_state.spin_angle_rad": 1.0}


@pytest.fixture(scope="module")
def drop_b():
    """sun2021_b (model B, two stations), 0.25 s, its touchdown perturbed from the case's."""
    cfg = rd.load_preset("sun2021_b").with_overrides({"stop.t_end_s": 0.25})
    truth = rd.simulate(cfg.with_overrides({**PERTURBED, "output.rate_hz": 200_000.0,
                                            "stop.stop_on_backward_whirl": False}))
    return cfg, truth


@pytest.fixture(scope="module")
def drop_a():
    cfg = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.2})
    truth = rd.simulate(cfg.with_overrides({**PERTURBED, "output.rate_hz": 200_000.0}))
    return cfg, truth


@pytest.mark.parametrize("which", ["a", "b"])
def test_a_clean_record_gives_the_simulated_forces(which, drop_a, drop_b):
    """Noiseless at 50 kHz with a wide filter: every impact's peak within 3 % (model A's
    AB-plane rotor with its gyroscopic coupling and unbalance; model B's two stations through
    its translation and tilt)."""
    cfg, truth = drop_a if which == "a" else drop_b
    rec = synth_record(truth, 50_000.0)
    rec = Record(rec.time_s, rec.spin_speed_rad_s, rec.planes, 1e-8, rec.meta)
    out = reconstruct_forces(rec, cfg, q=1e3)
    for st, e in peak_errors(out, truth).items():
        assert e.size >= 5, st
        assert np.max(np.abs(e)) < 0.03, (st, e)
    # between contacts the force is nought to within its band
    fn = out.normal_force_N["upper"]
    quiet = np.interp(out.time_s, truth.dataset.time.values,
                      truth.dataset.normal_force.isel(station=0).values) == 0.0
    assert np.median(np.abs(fn[quiet])) < 0.02 * fn.max()


def test_at_20_khz_and_2_um_the_peaks_and_their_band(drop_b):
    """The measured accuracy on model B (the table in docs/estimate.md): at 20 kHz and 2 µm,
    the median peak error within 10 %, 3 in 4 peaks within 10 %, and the band (1 σ with the
    calibration's error) covers the truth at 2 σ for 9 in 10 peaks."""
    cfg, truth = drop_b
    rec = synth_record(truth, 20_000.0, 2e-6, seed=3, quantum_m=1e-7)
    out = reconstruct_forces(rec, cfg)
    cal = out.meta["calibration"]
    assert cal["q"] == out.q and cal["n_impacts"] >= 10
    errs = np.concatenate(list(peak_errors(out, truth).values()))
    assert abs(np.median(errs)) < 0.10
    assert np.mean(np.abs(errs) <= 0.10) >= 0.75
    ds = truth.dataset
    t = out.time_s
    covered = []
    for k, st in enumerate(out.normal_force_N):
        for imp in out.impacts[st]:
            i = int(np.searchsorted(t, imp["peak_time_s"]))
            m = (ds.time.values >= t[i] - 3e-4) & (ds.time.values <= t[i] + 3e-4)
            true = float(ds.normal_force.values[m, k].max())
            if true > 0.2 * ds.normal_force.values[:, k].max():
                covered.append(abs(imp["peak_N"] - true) <= 2.0 * imp["peak_sd_N"])
    assert len(covered) >= 10 and np.mean(covered) >= 0.9


def test_sensor_planes_away_from_the_stations_are_mapped(drop_b):
    cfg, truth = drop_b
    rec = synth_record(truth, 20_000.0)
    heights = {"nde": 0.9, "de": 0.1}  # both above the centre: the lower station far off
    planes = _planes_at(rec, {"upper": 0.6, "lower": -0.6}, heights, list(heights), cfg)
    away = Record(rec.time_s, rec.spin_speed_rad_s, planes, None, {"plane_heights": heights})
    back = station_planes(away, cfg)
    for st in ("upper", "lower"):
        np.testing.assert_allclose(back.planes[st][0], rec.planes[st][0], rtol=0, atol=1e-15)
    # the forces from the planes away from the stations are those from the stations'
    a = reconstruct_forces(Record(rec.time_s, rec.spin_speed_rad_s, rec.planes, 1e-7), cfg, q=10.0)
    b = reconstruct_forces(Record(away.time_s, away.spin_speed_rad_s, away.planes, 1e-7,
                                  away.meta), cfg, q=10.0)
    for st in ("upper", "lower"):
        top = a.normal_force_N[st].max()
        np.testing.assert_allclose(b.normal_force_N[st], a.normal_force_N[st], atol=0.05 * top)
    with pytest.raises(ValueError, match="two planes at different heights"):
        station_planes(Record(rec.time_s, rec.spin_speed_rad_s, {"nde": planes["nde"]}, None,
                              {"plane_heights": {"nde": 0.75}}), cfg)


def test_the_cli_writes_the_forces_summary_and_figure(drop_a, tmp_path):
    _, truth = drop_a
    path = write_record(synth_record(truth, 20_000.0, 2e-6, seed=1), tmp_path / "rec.parquet")
    r = CliRunner().invoke(app, ["forces", str(path), "--preset", "sun2021", "-o",
                                 str(tmp_path / "f.csv"), "--summary", str(tmp_path / "f.json"),
                                 "--plot", str(tmp_path / "f.png")])
    assert r.exit_code == 0, r.output
    assert "upper:" in r.output and "impacts, the largest" in r.output
    import pandas as pd

    df = pd.read_csv(tmp_path / "f.csv")
    assert list(df.columns) == ["time_s", "normal_force_upper_N", "normal_force_sd_upper_N"]
    s = json.loads((tmp_path / "f.json").read_text())
    assert s["impacts"]["upper"] and s["calibration"]["q"] == s["q"]
    assert (tmp_path / "f.png").stat().st_size > 1000
    r = CliRunner().invoke(app, ["forces", str(path), "--preset", "sun2021", "-o",
                                 str(tmp_path / "f.txt")])
    assert r.exit_code == 2 and "csv or .parquet" in r.output


def test_the_refusals(drop_b):
    cfg, truth = drop_b
    rec = synth_record(truth, 20_000.0)
    one = Record(rec.time_s, rec.spin_speed_rad_s, {"upper": rec.planes["upper"]})
    with pytest.raises(ValueError, match="two sensor planes"):
        reconstruct_forces(one, cfg)
    with pytest.raises(ValueError, match="rigid rotor's equations"):
        reconstruct_forces(rec, rd.load_preset("sun2021_flexible"))
    odd = Record(rec.time_s, rec.spin_speed_rad_s, {"middle": rec.planes["upper"]})
    with pytest.raises(ValueError, match="no station of that name and no height_m"):
        reconstruct_forces(odd, cfg)
    from rotordrop.record import RecordPlane, RecordSpec

    with pytest.raises(ValueError, match="'a' is given 2 times"):
        RecordSpec(planes=(RecordPlane(name="a", height_m=0.1, x="1", y="2"),
                           RecordPlane(name="a", height_m=0.2, x="3", y="4")))
    with pytest.raises(ValueError, match=r"a station.s \(station = …\) or one away"):
        RecordPlane(name="a", x="1", y="2")


def test_the_estimate_report_has_the_estimate_the_fit_and_the_forces(tmp_path):
    r = CliRunner().invoke(app, ["estimate", "examples/record_sun2021_ctf0.2.parquet", "--case",
                                 "examples/record_machine.toml", "--no-margin", "--report",
                                 str(tmp_path / "e.html")])
    assert r.exit_code == 0, r.output
    text = (tmp_path / "e.html").read_text()
    assert "c_Tf = 0.2" in text and "The spin-down" in text
    assert "Contact forces from the record" in text and text.count("<img") == 2
    r = CliRunner().invoke(app, ["estimate", "examples/record_sun2021_ctf0.2.parquet", "--case",
                                 "examples/record_machine.toml", "--route", "bogus"])
    assert r.exit_code == 2 and "allowed 'auto', 'direct', 'simulation'" in r.output
    r = CliRunner().invoke(app, ["estimate", "examples/record_sun2021_ctf0.2.parquet", "--case",
                                 "examples/record_machine.toml", "--report", str(tmp_path / "e.txt")])
    assert r.exit_code == 2 and "written as .html" in r.output


@pytest.fixture(scope="module")
def drop_supported():
    """examples/support_study.toml's machine (its AB on a 5 kg housing at 10 MN/m, 3 kN s/m)
    at c_Tf = 0.2: the housing moves by more than the clearance (0.67 mm)."""
    from rotordrop.casefile import read_case_file, split_study_sections
    from rotordrop.cases import build_config

    data, _ = split_study_sections(read_case_file("examples/support_study.toml"))
    cfg = build_config(data).with_overrides({
        "machine.stations.upper.bearing.friction_torque_coefficient": 0.2,
        "stop.t_end_s": 0.15, "stop.stop_on_backward_whirl": False})
    return cfg, rd.simulate(cfg.with_overrides({"output.rate_hz": 100_000.0}))


def test_a_supported_station_gives_its_contact_and_its_supports_force(drop_supported):
    """A station on a support: its contact force from the rotor's motion (the normal the
    force's own direction, the window the whole record), and the force its support carries,
    |m_h a_h + F|, from the housing accelerometers (the housing's own equation). On a clean
    record with the case's unbalance phase both follow the simulation's to 5 % RMS; with 2 µm
    of noise their band (2 σ) covers the simulation's at 19 in 20 samples."""
    cfg, truth = drop_supported
    ds = truth.dataset
    t_run = ds.time.values
    rec = synth_record(truth, 20_000.0, 1e-8, seed=1, accel_noise_m_s2=0.5)
    assert set(rec.housing_acceleration_m_s2) == {"upper"}
    out = reconstruct_forces(rec, cfg, q=10 ** 0.5, unbalance_phase_known=True)
    assert out.meta["whole_record_windows"] == ["upper"]
    sim_n = np.interp(out.time_s, t_run, ds.normal_force.isel(station=0).values)
    sim_s = np.interp(out.time_s, t_run, ds.support_force.isel(station=0).values)
    rms = lambda a: float(np.sqrt(np.mean(a * a)))  # noqa: E731
    assert rms(out.normal_force_N["upper"] - sim_n) < 0.05 * rms(sim_n)
    assert rms(out.support_force_N["upper"] - sim_s) < 0.05 * rms(sim_s)
    assert "support_force_upper_N" in out.frame()
    peak = out.summary()["support_force_max_N"]["upper"]
    assert peak["peak_N"] == pytest.approx(sim_s.max(), rel=0.1)
    noisy = synth_record(truth, 20_000.0, 2e-6, seed=2, accel_noise_m_s2=0.5)
    for known in (True, False):  # the filter calibrated on the case; the phase unknown bounded
        out = reconstruct_forces(noisy, cfg, unbalance_phase_known=known)
        inside = (np.abs(out.support_force_N["upper"] - sim_s)
                  <= 2.0 * out.support_force_sd_N["upper"])
        assert inside.mean() >= 0.95, (known, inside.mean())
        # a magnitude's noise is no impact: at 2 µm few stretches pass 5 σ
        assert len(out.impacts["upper"]) < 10, (known, len(out.impacts["upper"]))


def test_the_support_force_carries_the_housings_weight():
    """The housing's own equation (Eq. 2.3s) at rest, no contact, gravity across the axis:
    the support carries m_h g⊥."""
    from rotordrop.reconstruct import _support_force

    z = np.zeros(50)
    f, sd = _support_force(5.0, (z, z), np.array([0.0, -9.80665, 0.0]), np.zeros((50, 2)),
                           np.zeros((50, 2, 2)), 0.0)
    assert np.allclose(f, 5.0 * 9.80665, rtol=1e-12) and np.all(sd == 0.0)


def test_a_synchronous_whirl_needs_the_unbalance_phase():
    """In a forward whirl at about the spin speed the contact force and the unbalance turn
    together: with the phase unknown the smoother trades one for the other (46 % of the
    force, RMS, on a clean record of sun2021 once it rolls), with the case's phase it does
    not (0.23 %)."""
    cfg = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.6,
                                                    "initial_state.spin_angle_rad": 1.0})
    truth = rd.simulate(cfg.with_overrides({"output.rate_hz": 100_000.0}))
    ds = truth.dataset
    rec = synth_record(truth, 10_000.0)
    rec = Record(rec.time_s, rec.spin_speed_rad_s, rec.planes, 1e-8, rec.meta)
    sim = np.interp(rec.time_s, ds.time.values, ds.normal_force.isel(station=0).values)
    late = rec.time_s > 0.3
    err = {}
    for known in (False, True):
        out = reconstruct_forces(rec, cfg, q=10 ** 1.5, unbalance_phase_known=known)
        d = out.normal_force_N["upper"][late] - sim[late]
        err[known] = float(np.sqrt(np.mean(d * d)) / np.sqrt(np.mean(sim[late] ** 2)))
        if not known:
            # the band carries the trade's bound (unbalance_bound): it covers the force
            inside = np.abs(d) <= 2.0 * out.normal_force_sd_N["upper"][late]
            assert inside.mean() >= 0.95, inside.mean()
    assert err[False] > 0.2 and err[True] < 0.15 and err[True] < 0.5 * err[False], err
