"""A reduced paper-claim study inside ``make test``: few c_Tf points, short horizons, and the
convergence of the claim metrics on the calibrated preset (rtol / 10 moves them < 1 %)."""

import numpy as np
import pytest

import rotordrop as rd
from rotordrop.sweep import SweepSpec, sweep
from rotordrop.validation import evaluate_claims

CTF = "auxiliary_bearing.friction_torque_coefficient"


@pytest.fixture(scope="module")
def calibrated():
    return rd.load_preset("sun2021_calibrated")


@pytest.fixture(scope="module")
def reduced(calibrated):
    cfg = calibrated.with_overrides({"stop.t_end_s": 2.0})
    grid = sweep(cfg, SweepSpec(grid={CTF: [0.1, 0.3, 0.325, 0.36, 0.6, 1.0, 2.0]}), "serial").table
    return {c.number: c for c in evaluate_claims(grid, grid.iloc[0:0])}


@pytest.mark.parametrize("number", ["2", "3", "4a", "5"])
def test_reduced_claims(reduced, number):
    assert reduced[number].passed, reduced[number].measured


def test_reduced_claim_1_without_monte_carlo(reduced):
    # The sweep part of claim 1 holds; its Monte Carlo part needs the full study.
    assert "non-forward below 0.35: none" in reduced["1"].measured
    assert "non-backward above 0.5: none" in reduced["1"].measured


@pytest.mark.parametrize("ctf, keys", [
    # The metrics the claims use: claims 4a/4b read the first and the last window; the
    # middle window of a forward run holds the end of the transient bouncing, which is as
    # chaotic as any bounce count and is not a claim metric.
    (0.1, ["max_normal_force_early_N", "max_normal_force_by_window_N[0]",
           "max_normal_force_by_window_N[2]", "whirl_speed_steady_mean_rad_s",
           "steady_axial_position_m", "n_radial_contacts_early"]),
    (2.0, ["whirl_speed_at_check_rad_s", "max_radial_deflection_m",
           "first_time_above_force_threshold_s", "max_normal_force_by_window_N[0]",
           "steady_axial_position_m"]),
])
def test_claim_metrics_converge(calibrated, ctf, keys):
    from rotordrop.analysis.table import summary_row

    base = calibrated.with_overrides({CTF: ctf})
    a = summary_row(rd.simulate(base).summary)
    b = summary_row(rd.simulate(base.with_overrides({"solver.rtol": calibrated.solver.rtol / 10})).summary)
    for k in keys:
        assert np.isfinite(a[k]) and a[k] == pytest.approx(b[k], rel=0.01), k
