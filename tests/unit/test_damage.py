"""Damage per drop (issue 17, item 3): rainflow counting against ASTM E1049's example, the
Palmgren–Miner sum by hand, and the run's numbers against the same computed from its file in
one piece."""

from __future__ import annotations

import itertools
from collections import Counter

import numpy as np
import pytest

import rotordrop as rd
from rotordrop.analysis.damage import (
    Rainflow,
    drop_damage,
    race_point_cycles_per_revolution,
    rainflow,
    rating_ball_load,
)

ASTM = [-2, 1, -3, 5, -1, 3, -4, 4, -2]  # ASTM E1049-85 Fig. 6, the rainflow example
ASTM_CYCLES = {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}  # its Table 4


def _by_range(cycles):
    c = Counter()
    for r, _, n in cycles:
        c[round(r, 9)] += n
    return dict(c)


def test_rainflow_counts_the_astm_example():
    assert _by_range(rainflow(ASTM)) == ASTM_CYCLES
    # the same history densely sampled, and fed in pieces of any length, counts the same
    dense = np.interp(np.linspace(0, 8, 1601), np.arange(9), ASTM)
    assert _by_range(rainflow(dense)) == ASTM_CYCLES
    flow = Rainflow()
    for part in np.array_split(dense, 37):
        flow.add(part)
    assert _by_range(flow.finish()) == ASTM_CYCLES
    means = {(r, m) for r, m, _ in rainflow(ASTM)}
    assert (8.0, 1.0) in means and (4.0, 1.0) in means  # the full cycles -4→4 and -1→3


def _reference_rainflow(series):
    """ASTM E1049-85 §5.4.4 on a whole series, plainly: its reversals, then the stack."""
    x = [v for i, v in enumerate(series) if i == 0 or v != series[i - 1]]
    rev = [x[0]] + [x[i] for i in range(1, len(x) - 1)
                    if (x[i] - x[i - 1]) * (x[i + 1] - x[i]) < 0] + ([x[-1]] if len(x) > 1 else [])
    stack, out = [], []
    for v in rev:
        stack.append(v)
        while len(stack) >= 3:
            a, b = abs(stack[-1] - stack[-2]), abs(stack[-2] - stack[-3])
            if a < b:
                break
            if len(stack) == 3:
                out.append((b, 0.5 * (stack[-2] + stack[-3]), 0.5))
                stack.pop(0)
            else:
                out.append((b, 0.5 * (stack[-2] + stack[-3]), 1.0))
                stack[-3:] = [stack[-1]]
    out += [(abs(b - a), 0.5 * (a + b), 0.5) for a, b in itertools.pairwise(stack)]
    return out


@pytest.mark.parametrize("seed", range(6))
def test_rainflow_matches_a_plain_count_of_random_series_fed_in_any_pieces(seed):
    rng = np.random.default_rng(seed)
    series = np.round(np.cumsum(rng.normal(size=int(rng.integers(2, 3000)))), 1)
    series[rng.integers(0, series.size, series.size // 10)] = 0.0  # plateaus and repeats
    ref = sorted(_reference_rainflow(list(series)))
    flow = Rainflow()
    for part in np.array_split(series, int(rng.integers(1, 60))):
        flow.add(part)
    got = sorted(map(tuple, flow.finish().tolist()))
    assert len(got) == len(ref) and np.allclose(got, ref, rtol=0, atol=1e-12)


def test_rainflow_stays_inside_its_arrays(monkeypatch):
    """The compiled count checks no bounds: its Python body on numpy arrays does, and raises on
    a write past the stack's or the cycles' end (random series, pieces of any length)."""
    from rotordrop.analysis import damage

    monkeypatch.setattr(damage, "_count_reversals", damage._count_reversals.py_func)
    rng = np.random.default_rng(7)
    for _ in range(20):
        series = np.cumsum(rng.normal(size=int(rng.integers(2, 400))))
        flow = Rainflow()
        for part in np.array_split(series, int(rng.integers(1, 40))):
            flow.add(part)
        got, ref = sorted(map(tuple, flow.finish().tolist())), sorted(_reference_rainflow(list(series)))
        assert len(got) == len(ref) and np.allclose(got, ref, rtol=0, atol=1e-12)


def test_finish_leaves_the_count_as_it_was():
    flow = Rainflow()
    flow.add(np.array(ASTM[:5], dtype=float))
    first = flow.finish()
    assert np.array_equal(flow.finish(), first)
    flow.add(np.array(ASTM[5:], dtype=float))
    assert _by_range(flow.finish()) == ASTM_CYCLES


@pytest.mark.parametrize("preset", ["sun2021", "sun2021_calibrated"])
def test_the_rating_ball_load_makes_a_steady_load_iso_281s(preset):
    """Q_C is the largest ball load at the station's rated C (a duplex pair's, here), so a
    steady radial load F consumes (F/C)³ of the rating life per revolution, as ISO 281's
    L10 = (C/P)³ 10⁶ revolutions says."""
    ab = rd.load_preset(preset).machine.stations[0].bearing
    bearing, c = ab.bearing(), ab.rated_dynamic_load_N
    qc = rating_ball_load(bearing, c)
    for f, tol in ((c, 1e-9), (0.3 * c, 5e-2), (0.05 * c, 5e-2)):
        # exact at C; within a few % elsewhere (the contact angle moves with the load)
        q = bearing.max_ball_load(*bearing.deflections(f, 0.0))
        assert (q / qc) ** 3 == pytest.approx((f / c) ** 3, rel=tol)
    # a catalogue rating moves it with it
    assert rating_ball_load(bearing, 2 * c) > 1.5 * qc


def test_the_miner_sum_by_hand():
    ab = rd.load_preset("sun2021").machine.stations[0].bearing
    row = ab.row
    qc = rating_ball_load(ab.bearing(), ab.rated_dynamic_load_N)
    z, g = row.n_balls, row.ball_diameter_m * np.cos(row.contact_angle_rad) / row.pitch_diameter_m
    assert race_point_cycles_per_revolution(row) == pytest.approx(z * (1 - g) / 2)
    # two impacts from 0 to Q_C and to Q_C/2 (full cycles), 5e4 revolutions at Q_C/2
    cycles = [(qc, qc / 2, 1.0), (qc / 2, qc / 4, 1.0)]
    d = drop_damage(cycles, 5e4 * 0.5 ** 3, row, qc)
    by_hand_impacts = (1.0 + 0.5 ** 3) / (1e6 * z * (1 - g) / 2)
    assert d["damage_impacts"] == pytest.approx(by_hand_impacts, rel=1e-12)
    assert d["damage_rolling"] == pytest.approx(5e4 * 0.125 / 1e6, rel=1e-12)
    assert d["allowable_drops"] == pytest.approx(1 / (by_hand_impacts + 5e4 * 0.125 / 1e6))
    assert d["n_load_cycles"] == 2.0
    # the contact log is a floor under the impacts: three logged contacts at Q_C count three
    # cycles even where the samples resolved none
    d = drop_damage([], 0.0, row, qc, contact_peaks=[qc, qc, qc])
    assert d["damage_impacts"] == pytest.approx(3.0 / (1e6 * z * (1 - g) / 2), rel=1e-12)


def test_a_ripple_on_a_held_load_is_no_impact_cycle():
    """Below RANGE_GATE Q_C a cycle is not counted: a steady ball load with a ripple of 1e-5 Q_C
    (an integrator's tolerance-level noise) gives no impact damage, while the same ripple on
    impacts of 0.3 Q_C leaves the impacts' damage as it was."""
    from rotordrop.analysis.damage import RANGE_GATE

    ab = rd.load_preset("sun2021").machine.stations[0].bearing
    row = ab.row
    qc = rating_ball_load(ab.bearing(), ab.rated_dynamic_load_N)
    rng = np.random.default_rng(0)
    held = 0.5 * qc + 1e-5 * qc * rng.standard_normal(20_000)
    d = drop_damage(rainflow(held), 0.0, row, qc)
    assert d["n_load_cycles"] == 0.0 and d["damage_impacts"] == 0.0
    assert len(rainflow(held)) > 5_000  # what the count would otherwise have taken at 0.5 Q_C
    impacts = np.tile([0.0, 0.3 * qc], 50)
    clean = drop_damage(rainflow(impacts), 0.0, row, qc)
    noisy = drop_damage(rainflow(impacts + 1e-5 * qc * rng.standard_normal(impacts.size)), 0.0,
                        row, qc)
    assert clean["n_load_cycles"] == pytest.approx(noisy["n_load_cycles"])
    assert noisy["damage_impacts"] == pytest.approx(clean["damage_impacts"], rel=1e-3)
    # a range just above the gate is an impact cycle
    step = drop_damage([(1.01 * RANGE_GATE * qc, 0.5 * qc, 1.0)], 0.0, row, qc)
    assert step["n_load_cycles"] == 1.0


def test_the_damage_does_not_follow_the_integrators_frame():
    """The spin frame and the inertial one (the policy before the spin frame) ripple the steady
    whirl's ball load differently at the tolerance level; the damage per drop must not see it
    (ungated, the impacts' damage of this drop was 1.15e-6 against 6.2e-7, 26 515 cycles
    against 12 914, nearly all of them ripples below 0.1 N)."""
    from rotordrop.config import PRE_SPIN_FRAME_SOLVER

    cfg = rd.load_preset("sun2021")  # 20 s: the ripple grows in the steady whirl
    a = rd.simulate(cfg).summary
    b = rd.simulate(cfg.with_overrides({f"solver.{k}": v for k, v in PRE_SPIN_FRAME_SOLVER.items()})).summary
    for k in ("damage_impacts", "damage_rolling", "n_load_cycles"):
        assert a[k] == pytest.approx(b[k], rel=0.05), k


def test_a_runs_damage_from_its_file_in_one_piece():
    res = rd.simulate(rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.5}))
    s, ds = res.summary, res.dataset
    ab = res.config.machine.stations[0].bearing
    row = ab.row
    qc = rating_ball_load(ab.bearing(), ab.rated_dynamic_load_N)
    t = ds.time.values

    def first(name):
        return ds[name].values.reshape(t.size, -1)[:, 0]

    dt = np.diff(np.r_[t[0], t])
    revs = float(np.sum((first("max_ball_load") / qc) ** 3 * np.abs(first("inner_ring_speed"))
                        * dt) / (2 * np.pi))
    logged = ds.contact_peak_ball_load.values[ds.contact_channel.values == 0]
    ref = drop_damage(rainflow(first("max_ball_load_peak")), revs, row, qc, logged)
    for key in ("damage_rolling", "damage_impacts", "allowable_drops", "n_load_cycles"):
        assert s[key] == pytest.approx(ref[key], rel=1e-9), key
    assert s["n_load_cycles"] >= s["n_radial_contacts"] > 0  # at least a cycle per impact
    assert 0.0 < s["damage_per_drop"] < 1e-3  # a gentle forward drop costs little life


def test_the_impacts_converge_with_the_output_rate():
    """The rainflow count reads the sampled peaks, so the rate must resolve the load's valleys:
    the default 10 kHz agrees with 40 kHz on a dry whip (a quarter of the rate loses most
    cycles, which model.md §9.8 says)."""
    base = rd.load_preset("sun2021").with_overrides({
        "stop.t_end_s": 0.3, "auxiliary_bearing.friction_torque_coefficient": 2.0})
    fine = rd.simulate(base).summary
    finer = rd.simulate(base.with_overrides({"output.rate_hz": 40_000.0})).summary
    assert fine["damage_impacts"] == pytest.approx(finer["damage_impacts"], rel=2e-2)
    assert fine["n_load_cycles"] == pytest.approx(finer["n_load_cycles"], rel=5e-2)
