"""Whirl filter, classification, transition time and windowed maxima on known signals."""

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
    assert transition_time_paper(T, w, 520.0, 0.02) == pytest.approx(0.1 * np.log(25), abs=2e-4)


def test_transition_time_sliding_window():
    # window (max − min) ≈ 260 e^{-t/τ}(1 − e^{-W/τ}) <= 0.02·mean: roughly t ≈ τ ln(16.4)
    w = _settling()
    tt = transition_time_sliding(T, w, 0.1, 0.02)
    expected = 0.1 * np.log(260 * (1 - np.exp(-1)) / (0.02 * 515))
    assert tt == pytest.approx(expected, abs=0.01)


def test_transition_time_is_nan_when_never_settled():
    w = 500 + 50 * np.sign(np.sin(2 * np.pi * T / 0.3))
    assert np.isnan(transition_time_paper(T, w, 500.0, 0.02))
    assert np.isnan(transition_time_sliding(T, w, 0.1, 0.02))


def _classify(w, ring, omega=520.0, **kw):
    args = dict(had_contact=True, stopped_on_backward_whirl=False, end_window_s=0.05,
                ring_stopped_speed_rad_s=26.0, irregular_fluctuation=0.1)
    args.update(kw)
    return classify_whirl(T, w, np.full_like(T, ring), np.full_like(T, omega), **args)


def test_classification_rule():
    assert _classify(np.full_like(T, 520.0), 520.0) == "forward"
    assert _classify(np.full_like(T, -13700.0), 0.0) == "backward"
    assert _classify(np.full_like(T, -2000.0), 300.0) == "backward"  # |α̇| > 2Ω
    assert _classify(np.full_like(T, -200.0), 300.0) == "irregular"  # negative, ring still turning
    wandering = 300 + 250 * np.sin(2 * np.pi * T / 0.02)
    assert _classify(wandering, 500.0) == "irregular"
    assert _classify(np.full_like(T, 520.0), 520.0, had_contact=False) == "no_contact"
    assert _classify(np.full_like(T, 520.0), 520.0, stopped_on_backward_whirl=True) == "backward"


def test_windowed_maxima_against_brute_force():
    rng = np.random.default_rng(1)
    peak = rng.random(T.size)
    wins = [(0.0, 0.5), (0.5, 1.5), (1.5, 5.0), (5.0, 20.0)]
    got = windowed_maxima(T, peak, wins, t_end=2.0)
    assert got[0] == peak[T <= 0.5].max()
    assert got[1] == peak[(T > 0.5) & (T <= 1.5)].max()
    assert got[2] == peak[T > 1.5].max()  # partly reached: what exists
    assert np.isnan(got[3])  # never reached
