"""Touchdown records (``rotordrop.record``): files in and out, units, run files as records,
synthetic records' noise and quantisation, and the refusals."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import rotordrop as rd
from rotordrop.record import Record, RecordPlane, RecordSpec, read_record, synth_record, write_record


@pytest.fixture(scope="module")
def run():
    cfg = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.2,
                                                    "output.rate_hz": 40000})
    return rd.simulate(cfg)


@pytest.mark.parametrize("suffix", [".csv", ".parquet", ".nc"])
def test_a_record_round_trips_through_each_format(run, tmp_path, suffix):
    rec = synth_record(run, 20000, noise_m=1e-6, seed=4)
    back = read_record(write_record(rec, tmp_path / f"rec{suffix}"))
    rtol = 1e-9 if suffix == ".csv" else 0.0
    np.testing.assert_allclose(back.time_s, rec.time_s, rtol=rtol)
    np.testing.assert_allclose(back.spin_speed_rad_s, rec.spin_speed_rad_s, rtol=rtol)
    np.testing.assert_allclose(back.planes["upper"][0], rec.planes["upper"][0], rtol=rtol,
                               atol=1e-15)
    assert list(back.planes) == ["upper"]


def test_a_run_file_is_a_record(run, tmp_path):
    path = rd.save_result(run, tmp_path / "run.nc")
    rec = read_record(path)
    np.testing.assert_array_equal(rec.planes["upper"][0], run.dataset["x"].values[:, 0])
    np.testing.assert_array_equal(rec.spin_speed_rad_s, run.dataset["spin_speed"].values)


def test_a_records_own_columns_and_units_are_converted_once(run, tmp_path):
    rec = synth_record(run, 10000)
    df = pd.DataFrame({"t_ms": rec.time_s * 1e3, "sx_mm": rec.planes["upper"][0] * 1e3,
                       "sy_mm": rec.planes["upper"][1] * 1e3,
                       "n_rpm": rec.spin_speed_rad_s * 60.0 / (2 * np.pi)})
    df.to_csv(tmp_path / "m.csv", index=False)
    spec = RecordSpec(time="t_ms", time_unit="ms", spin_speed="n_rpm", spin_speed_unit="rpm",
                      planes=(RecordPlane(station="upper", x="sx_mm", y="sy_mm", unit="mm"),))
    back = read_record(tmp_path / "m.csv", spec)
    np.testing.assert_allclose(back.time_s, rec.time_s, rtol=1e-12)
    np.testing.assert_allclose(back.spin_speed_rad_s, rec.spin_speed_rad_s, rtol=1e-12)
    np.testing.assert_allclose(back.planes["upper"][1], rec.planes["upper"][1], rtol=1e-12)
    with pytest.raises(ValueError, match="no column 'time_s', 'spin_speed_rad_s'"):
        read_record(tmp_path / "m.csv")  # rotordrop's own names: none of them here
    with pytest.raises(ValueError, match="unit 'furlong/s'"):
        read_record(tmp_path / "m.csv", spec.model_copy(update={"spin_speed_unit": "furlong/s"}))


def test_synthetic_noise_and_quantisation_are_as_asked(run):
    clean = synth_record(run, 20000)
    noisy = synth_record(run, 20000, noise_m=3e-6, seed=1, quantum_m=1e-7)
    d = noisy.planes["upper"][0] - clean.planes["upper"][0]
    assert np.std(d) == pytest.approx(3e-6, rel=0.05)
    q = noisy.planes["upper"][0] / 1e-7
    np.testing.assert_allclose(q, np.round(q), atol=1e-6)
    again = synth_record(run, 20000, noise_m=3e-6, seed=1, quantum_m=1e-7)
    np.testing.assert_array_equal(again.planes["upper"][1], noisy.planes["upper"][1])
    with pytest.raises(ValueError, match="above the run's output rate"):
        synth_record(run, 80000)


def test_bad_records_are_refused():
    t = np.linspace(0.0, 1.0, 10)
    xy = {"upper": (np.zeros(10), np.zeros(10))}
    with pytest.raises(ValueError, match="time must increase"):
        Record(t[::-1].copy(), np.ones(10), xy)
    w = np.ones(10)
    w[3] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        Record(t, w, xy)
    with pytest.raises(ValueError, match="no sensor plane"):
        Record(t, np.ones(10), {})


def test_the_optional_channels_are_read_converted_and_used(run, tmp_path):
    """The axial position, the inner rings' speeds and the housings' accelerations, in a file's
    own units; a file without a time column at its rate; a measured ring that does not turn
    with the spin keeps the direct route's window shut."""
    rec = synth_record(run, 10000, noise_m=1e-6, seed=2, spin_noise_rad_s=0.01)
    assert rec.axial_m is not None and set(rec.ring_speed_rad_s) == {"upper"}
    back = read_record(write_record(rec, tmp_path / "own.parquet"))  # rotordrop's own names
    np.testing.assert_array_equal(back.axial_m, rec.axial_m)
    np.testing.assert_array_equal(back.ring_speed_rad_s["upper"], rec.ring_speed_rad_s["upper"])
    df = pd.DataFrame({"sx": rec.planes["upper"][0] * 1e6, "sy": rec.planes["upper"][1] * 1e6,
                       "n": rec.spin_speed_rad_s * 30 / np.pi, "zz": rec.axial_m * 1e3,
                       "ring": rec.ring_speed_rad_s["upper"] * 30 / np.pi,
                       "gx": np.full(rec.time_s.size, 1.0), "gy": np.zeros(rec.time_s.size)})
    df.to_csv(tmp_path / "m.csv", index=False)
    spec = RecordSpec.model_validate({
        "time": None, "rate_hz": 10000, "spin_speed": "n", "spin_speed_unit": "rpm",
        "axial": "zz", "axial_unit": "mm",
        "inner_ring_speeds": [{"station": "upper", "column": "ring", "unit": "rpm"}],
        "housing_accelerations": [{"station": "upper", "x": "gx", "y": "gy", "unit": "g0"}],
        "planes": [{"station": "upper", "x": "sx", "y": "sy", "unit": "um"}]})
    got = read_record(tmp_path / "m.csv", spec)
    np.testing.assert_allclose(got.time_s, rec.time_s - rec.time_s[0], atol=1e-12)
    np.testing.assert_allclose(got.axial_m, rec.axial_m, rtol=1e-12)
    np.testing.assert_allclose(got.ring_speed_rad_s["upper"], rec.ring_speed_rad_s["upper"],
                               rtol=1e-12)
    assert got.housing_acceleration_m_s2["upper"][0][0] == pytest.approx(9.80665)
    # as a [record] section says it (TOML has no null): a rate and no time column
    assert RecordSpec.model_validate({"rate_hz": 10000}).time is None
    with pytest.raises(ValueError, match="there is no time column"):
        RecordSpec.model_validate({"rate_hz": 10000, "time_unit": "ms"})
    with pytest.raises(ValueError, match="needs its rate_hz"):
        RecordSpec(time=None)
    with pytest.raises(ValueError, match="not both"):
        RecordSpec(time="t", rate_hz=1000.0)

    # the example record whirls forward: a ring measured at the spin keeps its window, a ring
    # measured at half of it closes it
    from rotordrop.estimate import steady_forward_window

    ex = read_record("examples/record_sun2021_ctf0.2.parquet")
    cfg = rd.load_preset("sun2021")
    i0, i1 = steady_forward_window(ex, cfg)
    ex.ring_speed_rad_s["upper"] = ex.spin_speed_rad_s.copy()
    assert steady_forward_window(ex, cfg) == (i0, i1)
    ex.ring_speed_rad_s["upper"] = 0.5 * ex.spin_speed_rad_s
    with pytest.raises(ValueError, match="no co-rotating forward whirl"):
        steady_forward_window(ex, cfg)
    # a plane away from the station, mapped to it, keeps the ring's channel (model A pivots)
    from rotordrop.record import station_planes

    x, y = ex.planes.pop("upper")
    ex.planes["mid"] = (0.5 * x, 0.5 * y)
    ex.meta["plane_heights"] = {"mid": 0.5 * cfg.machine.stations[0].height_m}
    at = station_planes(ex, cfg)
    np.testing.assert_allclose(at.planes["upper"][0], x, rtol=1e-12)
    assert at.ring_speed_rad_s["upper"] is ex.ring_speed_rad_s["upper"]
    with pytest.raises(ValueError, match="no co-rotating forward whirl"):
        steady_forward_window(at, cfg)
    from rotordrop.estimate import estimate

    ex.ring_speed_rad_s["lowr"] = ex.ring_speed_rad_s.pop("upper")
    with pytest.raises(ValueError, match="inner-ring speed at lowr: no such station"):
        estimate(ex, cfg)


def test_a_case_files_record_section_is_read_as_the_cli_reads_it(tmp_path):
    from pathlib import Path

    from rotordrop.record import read_record_spec

    examples = Path(__file__).resolve().parents[2] / "examples"
    spec = read_record_spec(examples / "record_machine.toml")
    assert spec.time == "time_s" and spec.noise_m == 2e-6
    assert [(p.station, p.x, p.y) for p in spec.planes] == [("upper", "x_upper_m", "y_upper_m")]
    rec = read_record(examples / "record_sun2021_ctf0.2.parquet", spec)
    assert list(rec.planes) == ["upper"]
    assert read_record_spec(examples / "sun2021_ctf0.4.toml") is None  # no [record] section
    bad = tmp_path / "bad.toml"
    bad.write_text('schema_version = 2\npreset = "sun2021"\n[record]\nnoise_m = -1.0\n')
    with pytest.raises(ValueError, match="noise_m"):
        read_record_spec(bad)
    with pytest.raises(rd.ConfigError):
        read_record_spec(tmp_path / "missing.toml")
