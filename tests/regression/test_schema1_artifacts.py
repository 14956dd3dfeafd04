"""What rotordrop wrote before schema 2 (968aa93, kept in ``data/``) still works: its run file
loads with its case upgraded and its numbers unchanged, and its study resumes without running
a finished case again."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import xarray as xr

import rotordrop as rd
from rotordrop.analysis.invariants import check_invariants
from rotordrop.analysis.metrics import touchdown_metrics
from rotordrop.config import PRE_SPIN_FRAME_SOLVER
from rotordrop.runfile import load_result
from rotordrop.sweep import SweepSpec, sweep

from .same import same

DATA = Path(__file__).parent / "data"
CTF1 = "auxiliary_bearing.friction_torque_coefficient"
# These artifacts were computed before the spin frame: the same cases are asked for with the
# step policy they ran with (a stored case states it; today's defaults are another one).
PRE = {f"solver.{k}": v for k, v in PRE_SPIN_FRAME_SOLVER.items()}


def test_a_schema_1_run_file_loads_with_its_case_upgraded():
    path = DATA / "runfiles" / "model_b_schema1.nc"
    res = load_result(path)
    try:
        with xr.open_dataset(path, engine="h5netcdf") as raw:
            stored = json.loads(raw.attrs["config_json"])
        assert stored["schema_version"] == 1 and "lower_bearing" in stored
        cfg = res.config
        assert cfg.schema_version == 2 and cfg.model == "rigid_5dof"
        assert [(s.name, s.radial_clearance_m) for s in cfg.machine.stations] == [
            ("upper", 1.9e-4), ("lower", 2.0e-4)]
        # the case it was run with, built today from the same schema-1 keys
        assert cfg == rd.load_preset("sun2021_b").with_overrides(
            {"stop.t_end_s": 0.02, "solver.output_rate_hz": 2000.0,
             "lower_bearing.radial_clearance_m": 2.0e-4, **PRE})
        fresh = touchdown_metrics(res.dataset, cfg, res.stats)
        shared = [k for k in fresh if k in res.summary]
        assert len(shared) > 40
        differ = [k for k in shared if not same(fresh[k], res.summary[k])]
        assert not differ, {k: (res.summary[k], fresh[k]) for k in differ}
        assert check_invariants(res.dataset, cfg, res.summary, res.stats) == []
    finally:
        res.close()


def test_a_schema_1_study_resumes_without_running_a_case(tmp_path):
    out = tmp_path / "study"
    shutil.copytree(DATA / "studies" / "study_schema1", out)
    manifest = json.loads((out / "sweep.json").read_text())
    assert manifest["base_config"]["schema_version"] == 1
    base = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.01, **PRE})

    def never(*args, **kwargs):
        raise AssertionError("a finished case was run again")

    res = sweep(base, SweepSpec(grid={CTF1: [0.1, 2.0]}), workers=1, out_dir=out, resume=True,
                write_runs=False, runner=never)
    assert (res.n_run, res.n_skipped, res.n_failed) == (0, 2, 0)
    assert sorted(res.table[CTF1]) == [0.1, 2.0]
    # the same study asked for in schema-2 keys is the same study
    key2 = "machine.stations.upper.bearing.friction_torque_coefficient"
    res2 = sweep(base, SweepSpec(grid={key2: [0.1, 2.0]}), workers=1, out_dir=tmp_path / "new",
                 write_runs=False)
    assert sorted(res2.table["case_id"]) == sorted(res.table["case_id"])


def test_a_schema_1_study_whose_base_held_ignored_settings_resumes(tmp_path):
    """Its base set model B's static unbalance under model A (schema 1 ignored it, schema 2
    leaves it out), so its cases' ids are new ones; its rows are moved to them, not rerun."""
    from rotordrop.cases import build_config
    from rotordrop.sweep.spec import case_id_of

    out = tmp_path / "study"
    shutil.copytree(DATA / "studies" / "study_schema1_ignored", out)
    old_ids = {c["case_id"] for c in json.loads((out / "sweep.json").read_text())["cases"]}
    base = build_config({"rotor": {"static_unbalance_kg_m": 5e-3}}, preset="sun2021",
                        overrides={"stop.t_end_s": 0.005, **PRE})
    assert case_id_of(base.with_overrides({CTF1: 0.1})) not in old_ids

    def never(*args, **kwargs):
        raise AssertionError("a finished case was run again")

    res = sweep(base, SweepSpec(grid={CTF1: [0.1, 0.2]}), workers=1, out_dir=out, resume=True,
                write_runs=False, runner=never)
    assert (res.n_run, res.n_skipped, res.n_failed) == (0, 2, 0)
    assert not old_ids & set(res.table["case_id"])
    again = sweep(base, SweepSpec(grid={CTF1: [0.1, 0.2]}), workers=1, out_dir=out, resume=True,
                  write_runs=False, runner=never)  # and once more, under the new ids
    assert again.n_skipped == 2


def test_a_schema_1_study_of_cases_that_now_are_one_resumes(tmp_path):
    """A grid over a setting schema 1 ignored (model B's static unbalance under model A): its
    two cases are one case now; the resume records it once and runs nothing."""
    out = tmp_path / "study"
    shutil.copytree(DATA / "studies" / "study_schema1_twins", out)
    base = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.005, **PRE})

    def never(*args, **kwargs):
        raise AssertionError("a finished case was run again")

    grid = {"rotor.static_unbalance_kg_m": [0.0, 0.005]}
    res = sweep(base, SweepSpec(grid=grid), workers=1, out_dir=out, resume=True,
                write_runs=False, runner=never)
    assert (res.n_run, res.n_failed) == (0, 0) and len(set(res.table["case_id"])) == 1
    assert len(list((out / "cases").glob("*.json.replaced"))) == 1  # kept, out of the rows


def test_a_study_from_before_the_spin_frame_is_another_study_under_todays_steps(tmp_path):
    """Its cases ran in the inertial frame; asked for with today's default steps (the spin frame
    on this vertical machine) they are other cases: the resume refuses, naming the settings
    and how to resume it. Under the policy it ran with it resumes (the test above)."""
    import pytest

    out = tmp_path / "study"
    shutil.copytree(DATA / "studies" / "study_schema1", out)
    base = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.01})

    def never(*args, **kwargs):
        raise AssertionError("a case was run")

    with pytest.raises(ValueError, match=r"differs in solver\.contact_period_fraction, "
                       r"solver\.frame, solver\.max_step_contact_s\).*solver\.frame = 'inertial'"):
        sweep(base, SweepSpec(grid={CTF1: [0.1, 2.0]}), workers=1, out_dir=out, resume=True,
              write_runs=False, runner=never)
