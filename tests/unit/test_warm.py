"""``rotordrop warm-cache`` (``rotordrop.warm``): each model's integrator built ahead of a
first run; the CLI's refusals."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

import rotordrop.api
from rotordrop.cli import app
from rotordrop.models import PACKERS
from rotordrop.warm import WARM_PRESETS, WARM_T_END_S, warm_cache


def test_every_model_that_runs_from_case_files_has_a_preset_to_warm_it():
    from rotordrop.presets import load_preset

    assert set(WARM_PRESETS) == set(PACKERS)
    for model, preset in WARM_PRESETS.items():
        assert load_preset(preset).model == model


def test_warming_runs_each_model_once_on_its_own_preset(monkeypatch):
    """Each model named (once, whatever the repeats) gets a short run of its own preset, in
    the order given: the run that compiles its integrator."""
    runs = []
    monkeypatch.setattr(rotordrop.api, "simulate",
                        lambda cfg: runs.append((cfg.model, cfg.stop.t_end_s)))
    got = warm_cache(["rigid_5dof", "rigid_3dof", "rigid_5dof"])
    assert list(got) == ["rigid_5dof", "rigid_3dof"]
    assert runs == [("rigid_5dof", WARM_T_END_S), ("rigid_3dof", WARM_T_END_S)]
    runs.clear()
    assert list(warm_cache()) == list(WARM_PRESETS) and len(runs) == len(WARM_PRESETS)


def test_the_command_warms_and_says_so():
    """A real run of model A (compiled or loaded): the command's line per model."""
    r = CliRunner().invoke(app, ["warm-cache", "--model", "rigid_3dof"])
    assert r.exit_code == 0, r.output
    assert r.output.startswith("rigid_3dof: ready (")


def test_an_unknown_model_is_refused():
    with pytest.raises(ValueError, match="allowed rigid_3dof"):
        warm_cache(["A"])
    r = CliRunner().invoke(app, ["warm-cache", "--model", "nope"])
    assert r.exit_code == 2 and "--model nope" in r.output
