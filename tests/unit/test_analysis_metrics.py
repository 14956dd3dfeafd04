"""Whirl filter, the paper's whirl verdict, transition time and windowed maxima on known signals."""

import numpy as np
import pytest

from rotordrop.analysis import (
    classify_whirl,
    filtered_whirl_speed,
    transition_time_paper,
    transition_time_sliding,
    windowed_maxima,
)

T = np.arange(0, 2.0 + 1e-12, 1e-4)


def test_filter_of_a_linear_angle_is_exact():
    w = filtered_whirl_speed(T, 500.0 * T, 0.012)
    assert np.allclose(w, 500.0, rtol=1e-12)


def test_filter_averages_a_fluctuation_over_its_period():
    # α̇ = 500 + 100 sin(2π t / 0.012): one-period average is exactly 500.
    p = 0.012
    alpha = 500 * T - 100 * p / (2 * np.pi) * np.cos(2 * np.pi * T / p)
    w = filtered_whirl_speed(T, alpha, p)
    inner = (T > p) & (T < T[-1] - p)
    assert np.allclose(w[inner], 500.0, rtol=1e-6)


def _settling(tau=0.1, final=520.0):
    return final * (1 - 0.5 * np.exp(-T / tau))


def test_transition_time_paper_rule_matches_the_analytic_settling_time():
    # |w − 520| = 260 e^{-t/τ} <= 0.02·520  <=>  t >= τ ln(25)
    w = _settling()
    assert transition_time_paper(T, w, 1.0, 0.05, 0.02) == pytest.approx(0.1 * np.log(25), abs=2e-4)


def test_transition_time_does_not_depend_on_the_run_length():
    # A settled whirl that then winds down slowly (0.5 %/s): T_t against the final value would
    # grow with the run's length; against the steady value found ahead it does not.
    long_t = np.arange(0, 60.0 + 1e-12, 1e-3)
    w = 520.0 * (1 - 0.5 * np.exp(-long_t / 0.1)) * np.exp(-0.005 * long_t)
    short = long_t <= 20.0
    tt_20 = transition_time_paper(long_t[short], w[short], 1.0, 0.05, 0.02)
    tt_60 = transition_time_paper(long_t, w, 1.0, 0.05, 0.02)
    assert 0.3 < tt_20 < 0.35
    assert tt_60 == tt_20


def test_transition_time_sliding_window():
    # window (max − min) ≈ 260 e^{-t/τ}(1 − e^{-W/τ}) <= 0.02·mean: roughly t ≈ τ ln(16.4)
    w = _settling()
    tt = transition_time_sliding(T, w, 0.1, 0.02)
    expected = 0.1 * np.log(260 * (1 - np.exp(-1)) / (0.02 * 515))
    assert tt == pytest.approx(expected, abs=0.01)


def test_transition_time_is_nan_when_never_settled():
    w = 500 + 50 * np.sign(np.sin(2 * np.pi * T / 0.3))
    assert np.isnan(transition_time_paper(T, w, 1.0, 0.05, 0.02))
    assert np.isnan(transition_time_sliding(T, w, 0.1, 0.02))


def _classify(rate, ring, omega=520.0, t0=0.45, t1=0.5, had_contact=True):
    """The verdict for a whirl speed α̇(t) given as an array (integrated to the angle)."""
    alpha = np.concatenate([[0.0], np.cumsum(0.5 * (rate[1:] + rate[:-1]) * np.diff(T))])
    return classify_whirl(T, alpha, np.full_like(T, ring), np.full_like(T, omega), t0, t1,
                          filter_s=0.012, ring_stopped_speed_rad_s=26.0, had_contact=had_contact)


def test_whirl_verdict_is_the_sign_of_the_mean_whirl_speed():
    v = _classify(np.full_like(T, 520.0), 520.0)
    assert (v.direction, v.kind) == ("forward", "forward")
    assert v.mean_whirl_speed_rad_s == pytest.approx(520.0, rel=1e-9)
    assert _classify(np.full_like(T, -13700.0), 0.0).kind == "dry_whip"  # ring stopped
    assert _classify(np.full_like(T, -2000.0), 300.0).kind == "dry_whip"  # |α̇| > 2Ω
    # The paper's criterion: a bouncing backward whirl with the ring turning is backward too.
    bouncing = -300.0 + 150.0 * np.sin(2 * np.pi * T / 0.004)
    v = _classify(bouncing, 500.0)
    assert (v.direction, v.kind) == ("backward", "backward_rub")
    # Irregular only where the sign itself keeps changing in the window.
    wandering = 100 + 250 * np.sin(2 * np.pi * T / 0.02)
    assert _classify(wandering, 500.0).direction == "irregular"
    # One change of sign inside the window (a whirl turning backward): the mean decides.
    turning = np.where(T < 0.49, 400.0, -4000.0)
    assert _classify(turning, 500.0).direction == "backward"
    assert _classify(np.full_like(T, 520.0), 520.0, had_contact=False).direction == "no_contact"


def test_stop_rule_kinds():
    from rotordrop.touchdown.whirl import stops_run

    rub = _classify(np.full_like(T, -300.0), 500.0)
    whip = _classify(np.full_like(T, -13700.0), 0.0)
    fwd = _classify(np.full_like(T, 520.0), 520.0)
    assert stops_run(rub, "backward") and stops_run(whip, "backward")
    assert not stops_run(rub, "dry_whip") and stops_run(whip, "dry_whip")
    assert not stops_run(fwd, "backward")


def test_windowed_maxima_against_brute_force():
    rng = np.random.default_rng(1)
    peak = rng.random(T.size)
    wins = [(0.0, 0.5), (0.5, 1.5), (1.5, 5.0), (5.0, 20.0)]
    got = windowed_maxima(T, peak, wins, t_end=2.0)
    assert got[0] == peak[T <= 0.5].max()
    assert got[1] == peak[(T > 0.5) & (T <= 1.5)].max()
    assert got[2] == peak[T > 1.5].max()  # partly reached: what exists
    assert np.isnan(got[3])  # never reached
