"""The right-hand side's arithmetic, arranged for a short chain of dependent operations
(docs/architecture.md, *Speed*), against the textbook forms it replaced: equal to rounding over
randomised inputs, and equal in the edge cases (no deflection, no load, a clipped damped load,
pow's 0^0)."""

import math

import numpy as np
import pytest

from rotordrop.bearing.loads import load_distribution_u
from rotordrop.bearing.torque import power
from rotordrop.models.common.physics import sopanen_damped_force, sopanen_force_ratio

RNG = np.random.default_rng(19)


def _damped_textbook(f_el: float, d: float, rate: float, c_d: float, n: float) -> float:
    """Eq. 5.1 as written: max(F_el + c_d k δ̇, 0) with k = n F_el/δ."""
    if d <= 0.0 or f_el <= 0.0:
        return 0.0
    return max(f_el + c_d * (n * f_el / d) * rate, 0.0)


def test_the_damped_force_is_eq_5_1_to_rounding():
    for _ in range(2000):
        f_el = float(10 ** RNG.uniform(-2, 6))
        d = float(10 ** RNG.uniform(-9, -3))
        rate = float(RNG.normal(0.0, 0.3))
        c_d = float(10 ** RNG.uniform(-6, -3))
        n = float(RNG.choice([1.5, 10.0 / 9.0]))
        f, k = sopanen_damped_force(f_el, d, rate, c_d, n)
        want = _damped_textbook(f_el, d, rate, c_d, n)
        # relative to F_el: where the clip cancels F_el + c_d k δ̇, the two lose the same digits
        assert f == pytest.approx(want, rel=1e-12, abs=1e-9 * f_el)
        assert k == n * f_el / d
        assert f == f_el * sopanen_force_ratio(d, rate, c_d, n)


@pytest.mark.parametrize(("f_el", "d", "rate"), [(0.0, 1e-5, 0.1), (100.0, 0.0, 0.1),
                                                 (100.0, -1e-6, 0.1), (-5.0, 1e-5, 0.1)])
def test_no_deflection_or_no_load_gives_no_force(f_el, d, rate):
    assert sopanen_damped_force(f_el, d, rate, 1e-4) == (0.0, 0.0)


def test_a_fast_withdrawal_clips_the_force_at_zero_and_no_rate_leaves_it_elastic():
    assert sopanen_force_ratio(1e-6, -1.0, 1e-4) == 0.0  # 1 − 1.5·1e-4·1/1e-6 < 0
    assert sopanen_damped_force(500.0, 1e-6, -1.0, 1e-4) == (0.0, 1.5 * 500.0 / 1e-6)
    assert sopanen_damped_force(500.0, 1e-6, 0.0, 1e-4)[0] == 500.0
    assert sopanen_force_ratio(0.0, 1.0, 1e-4) == 0.0


def test_power_is_pow_within_a_few_ulp_and_pow_outside_its_fast_path():
    # Its error grows with |y ln x| (the rounding of y ln x, magnified by exp): within
    # (2 + 2 |y ln x|) ulp, over what the kernels take (P0/C0 from 1e-6 to 2 with Palmgren's y,
    # ν n from 2e3 to 1e7 with 2/3: at most 24 ulp) and beyond.
    cases = [(10 ** RNG.uniform(-6, 0.3, 3000), RNG.choice([0.0, 0.33, 0.4, 0.55], 3000)),
             (10 ** RNG.uniform(3.3, 7, 3000), np.full(3000, 2.0 / 3.0)),
             (10 ** RNG.uniform(-12, 12, 3000), RNG.uniform(0.0, 3.0, 3000))]
    for xs, ys in cases:
        for xi, yi in zip(xs.tolist(), ys.tolist(), strict=True):
            want = xi**yi
            bound = 2.0 + 2.0 * abs(yi * math.log(xi))
            assert abs(power(xi, yi) - want) <= bound * math.ulp(want), (xi, yi)
    assert power(0.0, 0.0) == 1.0  # pow's 0^0, Palmgren's power of an idle roller row
    assert power(0.0, 0.33) == 0.0
    assert math.isnan(power(math.nan, 0.33))  # a non-finite value still shows
    assert power(math.inf, 0.33) == math.inf


def _u_textbook(dr, da, Ar0, Aa0, dAr=0.0, dAa=0.0, dSG=0.0):
    """Eq. 4.9 as written: ε = ½(1 + δ_a tan α'_c / δ_r), u = ε/(1 + ε), with the thermal
    approach over cos α'_c."""
    Ar = Ar0 + dr + dAr
    Aa = max(Aa0 + da, 0.0) + dAa
    Aa = max(Aa, 0.0)
    num = dr + da * Aa / Ar + dAr + dAa * Aa / Ar - dSG * math.hypot(Ar, Aa) / Ar
    return 0.0 if num <= 0.0 else num / (num + 2.0 * dr)


def test_the_load_distribution_factor_is_eq_4_9_to_rounding():
    SG, a0 = 2.7e-4, math.radians(25.0)
    Ar0, Aa0 = SG * math.cos(a0), SG * math.sin(a0)
    for _ in range(2000):
        dr = float(10 ** RNG.uniform(-8, -4))
        da = float(RNG.uniform(-2e-5, 5e-5))
        th = RNG.uniform(-3e-6, 3e-6, 3) if RNG.random() < 0.5 else np.zeros(3)
        got = load_distribution_u(dr, da, SG, Ar0, Aa0, 0.0, *map(float, th))
        want = _u_textbook(dr, da, Ar0, Aa0, *map(float, th))
        assert (got > 0.0) == (want > 0.0)
        assert got == pytest.approx(want, rel=1e-9)
    # a groove grown past its own centre carries nothing (the quotients' form divided by 0)
    assert load_distribution_u(1e-6, 0.0, SG, Ar0, Aa0, 0.0, -2.0 * Ar0) == 0.0
