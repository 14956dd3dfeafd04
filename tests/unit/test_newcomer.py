"""A newcomer's first hour: plausible values, a case's own name, units at every entry point, one
set of ratings, errors that point at the fix, the conventions of the files, any case shown with
its origins."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

import rotordrop as rd
from rotordrop.plausibility import implausible_values

CLI = [sys.executable, "-m", "rotordrop"]
ROOT_DIR = __import__("pathlib").Path(__file__).resolve().parents[2]


def _cli(*args, cwd=None):
    return subprocess.run([*CLI, *args], capture_output=True, text=True, cwd=cwd)


# ---- 1. plausible ranges -------------------------------------------------------------------
@pytest.mark.parametrize("key, value, meant", [
    ("initial_state.spin_speed_rad_s", 18000.0, "rpm"),
    ("geometry.radial_clearance_m", 0.25, "mm"),
    ("rotor.journal_diameter_m", 100.0, "mm"),
    ("rotor.mass_kg", 240_000_000.0, None),
])
def test_a_unit_slip_is_named(key, value, meant):
    from rotordrop.overrides import schema2_key

    cfg = rd.load_preset("sun2021").with_overrides({key: value})
    found = [f for f in implausible_values(cfg) if f.key == schema2_key(cfg, key)]
    assert found, key
    assert found[0].meant == meant
    if meant:
        assert f"did you mean {value:g} {meant}?" in found[0].message()


@pytest.mark.parametrize("preset", ["sun2021", "sun2021_calibrated", "sun2021_b"])
def test_the_shipped_machines_are_plausible(preset):
    assert implausible_values(rd.load_preset(preset)) == []


def test_validate_warns_and_strict_refuses(tmp_path):
    case = tmp_path / "mine.toml"
    case.write_text('preset = "sun2021"\n[initial_state]\nspin_speed_rad_s = 18000\n'
                    '[solver]\noutput_rate_hz = 40000\n')
    r = _cli("params", "validate", str(case))
    assert r.returncode == 0 and "did you mean 18000 rpm?" in r.stderr
    r = _cli("params", "validate", str(case), "--strict")
    assert r.returncode == 2 and "implausible" in r.stderr
    out = tmp_path / "run.nc"
    r = _cli("simulate", str(case), "--strict", "--t-end", "1 ms", "-o", str(out))
    assert r.returncode == 2 and not out.exists()


def test_a_refused_plan_names_the_slip_behind_it():
    with pytest.raises(rd.ConfigError, match="did you mean 18000 rpm"):
        from rotordrop.cases import build_config

        build_config({"initial_state": {"spin_speed_rad_s": 18000}}, preset="sun2021")


# ---- 3. a case's name ----------------------------------------------------------------------
def test_a_case_is_named_after_its_file(tmp_path):
    case = tmp_path / "my_compressor.toml"
    case.write_text('preset = "sun2021"\n')
    out = tmp_path / "run.nc"
    r = _cli("simulate", str(case), "--t-end", "2 ms", "--quiet", "-o", str(out))
    assert r.returncode == 0, r.stderr
    res = rd.load_result(out)
    assert res.config.name == "my_compressor"
    assert "my_compressor" in res.dataset.attrs["title"]
    assert res.config.parameter_set == "sun2021"  # the provenance stays the preset's
    res.close()
    named = tmp_path / "other.toml"
    named.write_text('preset = "sun2021"\nname = "rig B, drop 3"\n')
    assert rd.load_config(named).case_name == "rig B, drop 3"


def test_simulate_without_a_case_says_what_it_runs(tmp_path):
    r = _cli("simulate", "--t-end", "1 ms", "--quiet", cwd=tmp_path)
    assert r.returncode == 0 and "running the preset 'sun2021'" in r.stderr


# ---- 4. units at every entry point ---------------------------------------------------------
def test_units_everywhere(tmp_path):
    cfg = rd.load_preset("sun2021").with_overrides({"geometry.radial_clearance_m": "0.2 mm",
                                                    "initial_state.spin_speed_rad_s": "18000 rev/min"})
    assert cfg.machine.stations[0].radial_clearance_m == pytest.approx(2e-4, rel=1e-15)
    assert cfg.initial_state.spin_speed_rad_s == pytest.approx(18000 * 2 * np.pi / 60, rel=1e-15)
    with pytest.raises(rd.ConfigError, match=r"rotor\.mass_kg"):
        rd.load_preset("sun2021").with_overrides({"rotor.mass_kg": "3 m"})
    r = _cli("simulate", "--t-end", "2 ms", "--quiet", "--summary-json", str(tmp_path / "s.json"))
    assert r.returncode == 0, r.stderr
    r = _cli("simulate", "--t-end", "2 furlongs", "--quiet")
    assert r.returncode == 2 and "stop.t_end_s" in r.stderr


# ---- 5. one set of ratings -----------------------------------------------------------------
def test_the_calculator_uses_the_ratings_simulate_uses(tmp_path):
    case = tmp_path / "cat.toml"
    case.write_text('preset = "sun2021"\n[auxiliary_bearing]\ndynamic_load_rating_N = "17.8 kN"\n'
                    'static_load_rating_N = "11.6 kN"\n')
    r = _cli("bearing", str(case), "--json", "--speed", "3000 rpm")
    assert r.returncode == 0, r.stderr
    import json

    table = json.loads(r.stdout)
    cfg = rd.load_config(case)
    assert table["dynamic_load_rating_N"] == cfg.machine.stations[0].bearing.rated_dynamic_load_N == 17800.0
    assert table["static_load_rating_N"] == cfg.machine.stations[0].bearing.rated_static_load_N == 11600.0
    assert table["dynamic_load_rating_is_estimate"] is False
    assert table["speed_rad_s"] == pytest.approx(100 * np.pi, rel=1e-15)


# ---- 6. errors that point at the fix -------------------------------------------------------
def test_errors_suggest_the_fix(tmp_path):
    r = _cli("simulate", "--set", "rotor.mas_kg=35")
    assert r.returncode == 2 and "did you mean 'mass_kg'?" in r.stderr
    r = _cli("simulate", "--set", "rotor.mass_kg", "35")
    assert r.returncode == 2 and "--set expects KEY=VALUE" in r.stderr
    assert "case file" not in r.stderr
    spec = tmp_path / "s.toml"
    spec.write_text('preset = "sun2021"\n[sweep]\nseeed = 3\n[sweep.grid]\n'
                    '"auxiliary_bearing.friction_torque_coefficient" = [0.1, 0.2]\n')
    r = _cli("sweep", str(spec), "-o", str(tmp_path / "out"))
    assert r.returncode == 2 and "sweep.seeed" in r.stderr and "did you mean 'seed'?" in r.stderr
    assert "errors.pydantic.dev" not in r.stderr
    r = _cli("sweep", "--help")
    assert "[sweep]" in r.stdout


# ---- 9. conventions ------------------------------------------------------------------------
def test_flags_and_validity_marker_follow_cf(tmp_path):
    res = rd.simulate(rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.02}))
    ds = res.dataset
    assert ds["valid"].dtype == np.int8
    assert list(ds["valid"].attrs["flag_values"]) == [0, 1]
    assert ds["radial_contact"].attrs["flag_meanings"] == "off on"
    assert list(ds["cylinder_mode"].attrs["flag_values"]) == [-1, 0, 1]
    path = rd.save_result(res, tmp_path / "r.nc")
    import xarray as xr

    with xr.open_dataset(path, engine="h5netcdf") as f:
        assert int(f.attrs["valid_result"]) == 1
        assert f["contact_channel"].attrs["flag_meanings"] == "radial axial radial_lower"


def test_binomial_intervals_are_scipys_exact_ones():
    from scipy.stats import beta

    from rotordrop.analysis.stats import clopper_pearson

    for k, n in ((0, 10), (3, 10), (10, 10), (17, 50)):
        lo, hi = clopper_pearson(k, n)
        assert lo == pytest.approx(0.0 if k == 0 else beta.ppf(0.025, k, n - k + 1), abs=1e-12)
        assert hi == pytest.approx(1.0 if k == n else beta.ppf(0.975, k + 1, n - k), abs=1e-12)


def test_report_of_several_runs_from_the_cli(tmp_path):
    paths = []
    for ctf in (0.1, 2.0):
        r = _cli("simulate", "--t-end", "5 ms", "--quiet", "--set",
                 f"auxiliary_bearing.friction_torque_coefficient={ctf}", "-o",
                 str(tmp_path / f"c{ctf}.nc"))
        assert r.returncode == 0, r.stderr
        paths.append(str(tmp_path / f"c{ctf}.nc"))
    r = _cli("report", *paths, "-o", str(tmp_path / "both.html"))
    assert r.returncode == 0, r.stderr
    text = (tmp_path / "both.html").read_text()
    assert "c_Tf = 0.1, 2" in text


# ---- 8. study outputs ----------------------------------------------------------------------
def test_study_table_has_run_files_and_a_long_window_table(tmp_path):
    from rotordrop.sweep import SweepSpec, load_sweep_table, sweep, windowed_long

    base = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.005})
    spec = SweepSpec(grid={"auxiliary_bearing.friction_torque_coefficient": [0.1, 0.2]})
    sweep(base, spec, "serial", out_dir=tmp_path / "st")
    df = load_sweep_table(tmp_path / "st")
    assert all((tmp_path / "st" / p).exists() for p in df["run_file"])
    long = windowed_long(df)
    n_win = len(df.attrs["force_windows_s"])
    assert set(long["metric"]) >= {"max_normal_force_by_window_N"}
    part = long[long["metric"] == "max_normal_force_by_window_N"]
    assert len(part) == len(df) * n_win
    firsts = part.drop_duplicates("window").sort_values("window")
    assert list(firsts["window_start_s"]) == [w[0] for w in df.attrs["force_windows_s"]]
    assert isinstance(long, pd.DataFrame)


# ---- 10. any case, with its origins --------------------------------------------------------
def test_params_show_takes_a_case_and_says_where_each_value_came_from(tmp_path):
    case = tmp_path / "mine.toml"
    case.write_text('preset = "sun2021"\n[rotor]\nmass_kg = "200 kg"\n')
    r = _cli("params", "show", str(case), "--set", "friction.coefficient=0.2", "--json")
    assert r.returncode == 0, r.stderr
    import json

    rows = {row["key"]: row for row in json.loads(r.stdout)}
    mass = rows["machine.rotor.mass_kg"]
    assert mass["kind"] == "file" and mass["value"] == "200" and mass["schema_1_key"] == "rotor.mass_kg"
    assert rows["machine.stations.upper.friction_coefficient"]["kind"] == "--set"
    assert rows["machine.rotor.journal_diameter_m"]["kind"] not in ("file", "--set", "default")
    assert rows["name"]["value"] == "mine"


# ---- 2. the model and every citation in the repository ------------------------------------
def test_no_citation_points_outside_the_repository():
    from pathlib import Path

    root = Path(__file__).resolve().parents[2]
    texts = [*root.glob("src/rotordrop/**/*.py"), *root.glob("docs/*.md"), root / "README.md",
             *root.glob("examples/*.toml")]
    for path in texts:
        text = path.read_text(encoding="utf-8")
        for bad in ("../shared", "shared/design", "calibration-notes", "shared/paper"):
            assert bad not in text, (path, bad)
    assert (root / "docs" / "model.md").exists()
    from rotordrop.presets import available_presets, preset_provenance

    for name in available_presets():
        for prov in preset_provenance(name).values():
            if "model.md" in prov.source + prov.note:
                assert "docs/model.md" in prov.source + prov.note, (name, prov)


# ---- 7. a first run says it compiles --------------------------------------------------------
def test_a_first_run_says_it_compiles(monkeypatch, capsys):
    import importlib

    driver = importlib.import_module("rotordrop.touchdown.driver")
    monkeypatch.setattr(driver, "compile_expected", lambda model="A": True)
    rd.simulate(rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.001}), progress=True)
    assert "compiling the rigid_3dof kernels (first run only" in capsys.readouterr().err
    monkeypatch.undo()
    assert driver.compile_expected() is False  # the kernels of this session are compiled


def test_a_study_file_validates_and_its_case_runs(tmp_path):
    """A case file with a [sweep] (or [calibrate]) section: params validate checks the section
    as its command would, simulate runs the case itself and says so."""
    case = tmp_path / "study.toml"
    case.write_text('preset = "sun2021"\n[sweep.grid]\n'
                    '"auxiliary_bearing.friction_torque_coefficient" = "0.1:2:5"\n')
    r = _cli("params", "validate", str(case))
    assert r.returncode == 0 and "[sweep]: 5 cases" in r.stdout, r.stderr
    r = _cli("simulate", str(case), "--t-end", "1 ms", "--quiet")
    assert r.returncode == 0 and "[sweep] section is for `rotordrop sweep`" in r.stderr
    bad = tmp_path / "bad.toml"
    bad.write_text('preset = "sun2021"\n[sweep]\nseeed = 1\n')
    r = _cli("params", "validate", str(bad))
    assert r.returncode == 2 and "did you mean 'seed'?" in r.stderr
    r = _cli("params", "validate", "examples/calibrate_first_impact.toml", cwd=ROOT_DIR)
    assert r.returncode == 0 and "[calibrate]: 2 parameters, 2 targets" in r.stdout
