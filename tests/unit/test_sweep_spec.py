"""Sweep specifications expand deterministically; seeds depend on the case index only."""

import numpy as np
import pytest

from rotordrop.analysis.stats import backward_probability, clopper_pearson
from rotordrop.sweep import SweepSpec, expand
from rotordrop.sweep.spec import Distribution, parse_grid

CTF = "auxiliary_bearing.friction_torque_coefficient"
PHASE = "rotor.unbalance_phase_rad"


@pytest.mark.parametrize("spec, values", [
    ("0.1:2:5", [0.1, 0.575, 1.05, 1.525, 2.0]),
    ("log:0.01:1:3", [0.01, 0.1, 1.0]),
    ("0.1,0.4,2", [0.1, 0.4, 2.0]),
    ([0.3, 0.35], [0.3, 0.35]),
])
def test_grid_axes(spec, values):
    assert parse_grid(CTF, spec) == pytest.approx(values, rel=1e-12)


def test_grid_values_with_units():
    assert parse_grid("geometry.radial_clearance_m", "0.1 mm,0.2 mm") == pytest.approx([1e-4, 2e-4])


@pytest.mark.parametrize("bad", ["0.1:2", "0.1:2:x", "log:0:1:3", "0.1:2:0"])
def test_bad_grid_axes(bad):
    with pytest.raises(ValueError, match=CTF):
        parse_grid(CTF, bad)


def test_product_and_zip(preset):
    prod = SweepSpec(grid={CTF: "0.1:2:4", "friction.coefficient": [0.1, 0.2]})
    assert prod.n_cases == 8
    z = SweepSpec(grid={CTF: [0.1, 0.2], "friction.coefficient": [0.1, 0.2]}, mode="zip")
    assert [c.overrides for c in expand(preset, z)] == [
        {CTF: 0.1, "friction.coefficient": 0.1}, {CTF: 0.2, "friction.coefficient": 0.2}]
    with pytest.raises(ValueError, match="equal length"):
        SweepSpec(grid={CTF: [0.1, 0.2, 0.3], "friction.coefficient": [0.1]}, mode="zip").grid_points()


def test_expansion_is_deterministic_and_ids_hash_the_config(preset):
    spec = SweepSpec(grid={CTF: "0.3:0.5:3"}, random={PHASE: "uniform:0:6.283185307179586"},
                     n_samples=4, seed=7)
    a, b = expand(preset, spec), expand(preset, spec)
    assert [(c.case_id, c.seed, c.overrides) for c in a] == [(c.case_id, c.seed, c.overrides) for c in b]
    assert len({c.case_id for c in a}) == 12
    cfg3 = preset.with_overrides(a[3].overrides)
    from rotordrop.sweep.spec import case_id_of

    assert case_id_of(cfg3) == a[3].case_id
    other = expand(preset, spec.model_copy(update={"seed": 8}))
    assert [c.overrides[PHASE] for c in other] != [c.overrides[PHASE] for c in a]


def test_case_draws_depend_on_index_only(preset):
    small = expand(preset, SweepSpec(random={PHASE: "uniform:0:1"}, n_samples=5, seed=3))
    large = expand(preset, SweepSpec(random={PHASE: "uniform:0:1"}, n_samples=20, seed=3))
    assert [c.overrides for c in small] == [c.overrides for c in large[:5]]
    assert [c.seed for c in small] == [c.seed for c in large[:5]]


def test_distributions():
    rng = np.random.default_rng(0)
    u = Distribution.parse("x_m", "uniform:1 mm:2 mm")
    assert (u.a, u.b) == pytest.approx((1e-3, 2e-3))
    draws = np.array([Distribution.parse("k", "normal:5:2").draw(rng) for _ in range(4000)])
    assert draws.mean() == pytest.approx(5, abs=0.15) and draws.std() == pytest.approx(2, rel=0.05)
    ln = np.array([Distribution.parse("k", "lognormal:0:0.5").draw(rng) for _ in range(4000)])
    assert np.median(ln) == pytest.approx(1.0, rel=0.05)
    with pytest.raises(ValueError, match="uniform:LOW:HIGH"):
        Distribution.parse("k", "beta:1:2")


def test_clopper_pearson_textbook_values():
    # k = 0 of n: upper bound 1 − (α/2)^(1/n); k = n: lower bound (α/2)^(1/n)
    assert clopper_pearson(0, 10) == pytest.approx((0.0, 1 - 0.025 ** 0.1))
    assert clopper_pearson(10, 10) == pytest.approx((0.025 ** 0.1, 1.0))
    lo, hi = clopper_pearson(5, 10)
    assert lo == pytest.approx(0.187086, abs=1e-5) and hi == pytest.approx(0.812914, abs=1e-5)


def test_backward_probability_leaves_invalid_runs_out():
    import pandas as pd

    df = pd.DataFrame({CTF: [0.4] * 5, "status": ["ok", "ok", "ok", "numerical_failure", "ok"],
                       "whirl_direction": ["backward", "forward", "backward", "backward", "irregular"]})
    p = backward_probability(df).iloc[0]
    assert (p["n"], p["n_backward"], p["n_invalid"], p["n_irregular"]) == (4, 2, 1, 1)
    assert p["p_backward"] == 0.5
