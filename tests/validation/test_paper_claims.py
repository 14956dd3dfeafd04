"""The paper's six claims on the calibrated preset: the full study (run by ``make validate``).

``make validate`` first runs ``python -m rotordrop.validation -o validation-output``, which
prints the claim table; this module then evaluates the same study from that folder (the
sweep engine resumes, so nothing is computed twice) and asserts every claim. Only
claim 4b (the steady forward force of about 1 kN) is known not to hold for any plausible
parameter set of model A (docs/validation.md); it is a strict expected failure, so that the
day it starts to hold the suite says so.
"""

import pytest

import rotordrop as rd
from rotordrop.validation import evaluate_claims, run_study

pytestmark = pytest.mark.validation


@pytest.fixture(scope="module")
def claims():
    grid, mc = run_study(rd.load_preset("sun2021_calibrated"), n_grid=28, n_mc=50,
                         out_dir="validation-output")
    assert len(grid) >= 25 and len(mc) >= 50 * 6
    return {c.number: c for c in evaluate_claims(grid, mc)}


@pytest.mark.parametrize("number", ["1", "2", "3", "4a", "5", "6"])
def test_claim_holds(claims, number):
    c = claims[number]
    assert c.passed, f"claim {number}: {c.measured}"


@pytest.mark.xfail(strict=True, reason="model A: the steady forward force is (J_d − J_p)/l² Ω² c + "
                   "U Ω² ≈ 2.2 kN when the first impacts reach 0.85 C (docs/validation.md)")
def test_claim_4b_steady_force_falls_to_about_1_kN(claims):
    assert claims["4b"].passed, claims["4b"].measured
