"""``rotordrop warm-cache`` (``rotordrop.warm``): each model's integrator built ahead of a
first run; the CLI's refusals."""

from __future__ import annotations

import pytest
from typer.testing import CliRunner

from rotordrop.cli import app
from rotordrop.models import PACKERS
from rotordrop.warm import WARM_PRESETS, warm_cache


def test_every_model_that_runs_from_case_files_has_a_preset_to_warm_it():
    from rotordrop.presets import load_preset

    assert set(WARM_PRESETS) == set(PACKERS)
    for model, preset in WARM_PRESETS.items():
        assert load_preset(preset).model == model


def test_warming_runs_the_model_and_says_how_long():
    got = warm_cache(["rigid_3dof"])
    assert list(got) == ["rigid_3dof"] and got["rigid_3dof"] > 0.0
    r = CliRunner().invoke(app, ["warm-cache", "--model", "rigid_3dof"])
    assert r.exit_code == 0, r.output
    assert "rigid_3dof: ready" in r.output


def test_an_unknown_model_is_refused():
    with pytest.raises(ValueError, match="allowed rigid_3dof"):
        warm_cache(["A"])
    r = CliRunner().invoke(app, ["warm-cache", "--model", "nope"])
    assert r.exit_code == 2 and "--model nope" in r.output
