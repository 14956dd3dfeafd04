"""A reduced paper-claim study inside ``make test``: few c_Tf points, short horizons, and the
convergence of the claim metrics on the calibrated preset (rtol / 10 moves them < 1 %)."""

import json
from pathlib import Path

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


# The metrics the claims use, per c_Tf: claims 4a/4b read the first and the last window; the
# middle window of a forward run holds the end of the transient bouncing, which is as chaotic
# as any bounce count and is not a claim metric.
CLAIM_METRICS = [
    (0.1, ["max_normal_force_early_N", "max_normal_force_by_window_N[0]",
           "max_normal_force_by_window_N[2]", "whirl_speed_steady_mean_rad_s",
           "steady_axial_position_m", "n_radial_contacts_early"]),
    (2.0, ["whirl_speed_at_check_rad_s", "max_radial_deflection_m",
           "first_time_above_force_threshold_s", "max_normal_force_by_window_N[0]",
           "steady_axial_position_m"]),
]


@pytest.mark.parametrize("ctf, keys", CLAIM_METRICS)
def test_claim_metrics_converge(calibrated, ctf, keys):
    from rotordrop.analysis.table import summary_row

    base = calibrated.with_overrides({CTF: ctf})
    a = summary_row(rd.simulate(base).summary)
    b = summary_row(rd.simulate(base.with_overrides({"solver.rtol": calibrated.solver.rtol / 10})).summary)
    for k in keys:
        assert np.isfinite(a[k]) and a[k] == pytest.approx(b[k], rel=0.01), k


# The claim metrics as the integrator gave them before the spin frame and the reordered
# right-hand side (written by 229a1d7 with the step policy of then, config.PRE_SPIN_FRAME_SOLVER,
# which gave 24626bf's numbers bit for bit). Not regenerated: they are the pre-change values.
PRE_CHANGE = json.loads((Path(__file__).parent / "data" / "claim_metrics_pre_change.json").read_text())


@pytest.mark.parametrize("variant", ["pre-change values", "caps / 10"])
@pytest.mark.parametrize("ctf, keys", CLAIM_METRICS)
def test_claim_metrics_hold_under_the_step_policy(calibrated, ctf, keys, variant):
    """The spin frame, its longer steps and the right-hand side's reordered arithmetic move no
    claim metric by 1 %: neither against the values before the change nor against the new caps
    divided by ten."""
    from rotordrop.analysis.table import summary_row
    from rotordrop.touchdown.pack import step_policy

    frame, h_contact, fraction = step_policy(calibrated)
    assert frame == "spin"  # the default on this vertical machine
    base = calibrated.with_overrides({CTF: ctf})
    a = rd.simulate(base)
    assert a.is_valid
    ra = summary_row(a.summary)
    if variant == "pre-change values":
        rb = PRE_CHANGE[str(ctf)]
    else:
        b = rd.simulate(base.with_overrides({"solver.max_step_contact_s": h_contact / 10,
                                             "solver.contact_period_fraction": fraction / 10}))
        assert b.is_valid
        rb = summary_row(b.summary)
    for k in keys:
        assert np.isfinite(ra[k]) and ra[k] == pytest.approx(rb[k], rel=0.01), (k, ra[k], rb[k])
    if variant == "pre-change values" and ctf == 0.1:
        # The point of the change: a forward whirl in a third of the steps or fewer.
        assert a.summary["n_steps_accepted"] < rb["n_steps_accepted"] / 3
