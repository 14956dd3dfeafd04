"""Run files: self-describing, identical on reload, written atomically."""

import json

import numpy as np
import pytest
import xarray as xr

import rotordrop as rd
from rotordrop.runfile import atomic_write


@pytest.fixture(scope="module")
def short_result():
    cfg = rd.load_preset("sun2021").with_overrides(
        {"stop.t_end_s": 0.02, "auxiliary_bearing.friction_torque_coefficient": 2.0})
    return rd.simulate(cfg)


def _same(a, b) -> bool:
    """Equal, bit for bit, with NaN equal to NaN (also inside lists)."""
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, float) and isinstance(b, float) and np.isnan(a) and np.isnan(b):
        return True
    return type(a) is type(b) and a == b


def test_round_trip_is_exact(tmp_path, short_result):
    path = rd.save_result(short_result, tmp_path / "run.nc")
    back = rd.load_result(path)
    xr.testing.assert_identical(short_result.dataset, back.dataset)
    for name in short_result.dataset.variables:
        a = short_result.dataset[name].values
        b = back.dataset[name].values
        assert a.dtype == b.dtype and a.tobytes() == b.tobytes(), name
    assert back.summary.keys() == short_result.summary.keys()
    assert all(_same(short_result.summary[k], back.summary[k]) for k in back.summary)
    assert back.stats.keys() == short_result.stats.keys()
    assert all(_same(short_result.stats[k], back.stats[k]) for k in back.stats)
    assert back.config == short_result.config
    assert back.termination == short_result.termination


def test_file_is_self_describing(tmp_path, short_result):
    path = rd.save_result(short_result, tmp_path / "run.nc", command="rotordrop simulate test")
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        a = dict(ds.attrs)
        assert ds["normal_force"].attrs["units"] == "N"
        assert ds["time"].attrs["units"] == "s"
        assert ds["x"].encoding.get("zlib") or ds["x"].encoding.get("compression") == "gzip"
    assert a["Conventions"].startswith("CF-")
    assert a["rotordrop_version"] == rd.__version__ and rd.__version__ in a["source"]
    assert "rotordrop simulate test" in a["history"]
    assert "Sun" in a["references"]
    assert a["parameter_set"] == "sun2021"
    assert a["valid_result"] == 1
    assert rd.Config.model_validate_json(a["config_json"]) == short_result.config
    assert "friction_torque_coefficient = 2.0" in a["case_toml"]
    prov = json.loads(a["provenance_json"])
    assert prov["machine.stations.upper.bearing.friction_torque_coefficient"]["kind"] == "case"
    assert prov["machine.stations.upper.radial_clearance_m"]["kind"] == "paper"
    assert json.loads(a["solver_settings_json"])["rtol"] == short_result.config.solver.rtol
    assert json.loads(a["solver_statistics_json"])["n_steps_accepted"] > 0
    assert json.loads(a["summary_json"])["termination"] == a["termination"]


def test_numerical_failure_is_marked_and_refused(tmp_path):
    cfg = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.01, "solver.max_steps": 5})
    res = rd.simulate(cfg)
    assert res.termination == "max_steps"
    path = rd.save_result(res, tmp_path / "failed.nc")
    with pytest.raises(ValueError, match="numerical failure"):
        rd.load_result(path)
    assert rd.load_result(path, allow_invalid=True).termination == "max_steps"


def test_atomic_write_leaves_nothing_on_interrupt(tmp_path):
    target = tmp_path / "x.nc"

    def write(tmp):
        tmp.write_bytes(b"partial")
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        atomic_write(target, write)
    assert list(tmp_path.iterdir()) == []


def test_not_a_run_file(tmp_path):
    p = tmp_path / "plain.nc"
    xr.Dataset({"a": ("t", np.arange(3.0))}).to_netcdf(p, engine="h5netcdf")
    with pytest.raises(ValueError, match="not a valid rotordrop run file"):
        rd.load_result(p)


def _rewrite_attrs(src, dst, **changes):
    with xr.open_dataset(src, engine="h5netcdf") as f:
        ds = f.load()
    for k, v in changes.items():
        if v is None:
            ds.attrs.pop(k, None)
        else:
            ds.attrs[k] = v
    for var in ds.variables.values():
        var.encoding = {}
    ds.to_netcdf(dst, engine="h5netcdf")
    return dst


def test_a_changed_summary_or_validity_marker_is_refused(tmp_path, short_result):
    from rotordrop.analysis.report import run_report_html

    path = rd.save_result(short_result, tmp_path / "run.nc")
    fake = json.dumps({**short_result.summary, "max_normal_force_N": 1.0,
                       "whirl_direction": "forward"})
    bad = _rewrite_attrs(path, tmp_path / "tampered.nc", summary_json=fake)
    with pytest.raises(ValueError, match="cannot be trusted"):
        rd.load_result(bad)
    res = rd.load_result(bad, allow_invalid=True)
    assert res.summary["valid_result"] is False
    assert "Not a valid result" in run_report_html(res)
    no_marker = _rewrite_attrs(path, tmp_path / "nomarker.nc", valid_result=None)
    with pytest.raises(ValueError):
        rd.load_result(no_marker)
    assert rd.load_result(no_marker, allow_invalid=True).summary["valid_result"] is False


def test_changed_data_are_refused(tmp_path, short_result):
    path = rd.save_result(short_result, tmp_path / "run.nc")
    with xr.open_dataset(path, engine="h5netcdf") as f:
        ds = f.load()
    ds["normal_force_peak"].values[:] = 1.0
    for var in ds.variables.values():
        var.encoding = {}
    ds.to_netcdf(tmp_path / "data.nc", engine="h5netcdf")
    with pytest.raises(ValueError, match="its data do not match"):
        rd.load_result(tmp_path / "data.nc")


@pytest.mark.parametrize("summary", ["[1, 2]", "{}", "7", "not json"])
def test_malformed_records_are_not_run_files(tmp_path, short_result, summary):
    path = rd.save_result(short_result, tmp_path / "run.nc")
    bad = _rewrite_attrs(path, tmp_path / "bad.nc", summary_json=summary)
    with pytest.raises(ValueError, match="run file"):
        rd.load_result(bad)


def test_missing_variables_are_not_a_run_file(tmp_path, short_result):
    path = rd.save_result(short_result, tmp_path / "run.nc")
    with xr.open_dataset(path, engine="h5netcdf") as f:
        ds = f.load().drop_vars("spin_speed")
    for var in ds.variables.values():
        var.encoding = {}
    ds.to_netcdf(tmp_path / "short.nc", engine="h5netcdf")
    with pytest.raises(ValueError, match="missing variables"):
        rd.load_result(tmp_path / "short.nc")
