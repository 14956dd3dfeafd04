"""The stations' thermal networks (``[machine.stations.thermal]``, model.md §12): the network
against its closed forms, the thermal growth against hand values, the heat balance of drops on
both models, the feedback switch, and the inputs."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

import rotordrop as rd
from rotordrop import thermal
from rotordrop.analysis.invariants import HEAT_BALANCE_TOLERANCE, heat_balance
from rotordrop.casefile import ConfigError
from rotordrop.config import stations
from rotordrop.models.common import layout as L
from rotordrop.models.common.thermal import thermal_growth, thermal_rates

# A network with every value given (none estimated), so the hand computations below are exact.
GIVEN = {"ambient_temperature_K": 300.0, "sleeve_heat_capacity_J_per_K": 150.0,
         "inner_ring_heat_capacity_J_per_K": 70.0, "balls_heat_capacity_J_per_K": 60.0,
         "outer_ring_heat_capacity_J_per_K": 85.0, "housing_heat_capacity_J_per_K": 500.0,
         "inner_ring_to_balls_W_per_K": 2.0, "balls_to_outer_ring_W_per_K": 2.5,
         "outer_ring_to_housing_W_per_K": 30.0, "housing_to_ambient_W_per_K": 8.0,
         "sleeve_to_rotor_W_per_K": 20.0}


def _case(preset: str = "sun2021", t_end: float = 0.3, **thermal_over):
    cfg = rd.load_preset(preset)
    name = cfg.machine.stations[0].name
    return cfg.with_overrides({f"machine.stations.{name}.thermal": {**GIVEN, **thermal_over},
                               "stop.t_end_s": t_end})


def _network(**over) -> thermal.Network:
    return thermal.networks(_case(**over))[0]


def _kernel_rhs(net: thermal.Network, sliding_W: float, rolling_W: float):
    """The kernels' own network rates (the function the solver calls), as an ODE in T."""
    p = net.kernel_block()
    n = L.N_TH_STATE

    def f(t, T):
        y = np.zeros(n)
        y[:5] = T
        dy = np.zeros(n)
        thermal_rates(y, 0, p, 0, sliding_W, rolling_W, dy)
        return dy[:5]
    return f


def test_steady_temperatures_against_the_series_chain_by_hand():
    # All the bearing's heat into the balls, none into the rub: the inner ring and the sleeve
    # are dead ends, and the chain balls - outer ring - housing - frame carries every watt.
    net = _network(rolling_heat_to_balls=1.0, rolling_heat_to_inner_ring=0.0)
    P = 40.0
    g = GIVEN
    rise_h = P / g["housing_to_ambient_W_per_K"]
    rise_o = rise_h + P / g["outer_ring_to_housing_W_per_K"]
    rise_b = rise_o + P / g["balls_to_outer_ring_W_per_K"]
    hand = np.array([0.0, rise_b, rise_b, rise_o, rise_h])
    np.testing.assert_allclose(net.steady_rise_K(0.0, P), hand, rtol=1e-12, atol=1e-12)
    # The kernels' rates, integrated to (many time constants) steady state, reach the same.
    tau = net.time_constants_s()[0]
    sol = solve_ivp(_kernel_rhs(net, 0.0, P), (0.0, 40.0 * tau), np.full(5, 300.0),
                    method="LSODA", rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(sol.y[:, -1] - 300.0, hand, rtol=1e-6, atol=1e-9)


def test_steady_temperatures_with_a_rub_split_between_sleeve_and_inner_ring():
    net = _network(sliding_heat_to_sleeve=0.3)
    P = 25.0
    g = GIVEN
    # The sleeve's share leaves through the rotor body; the inner ring's crosses the chain.
    q_i = 0.7 * P
    rise_h = q_i / g["housing_to_ambient_W_per_K"]
    rise_o = rise_h + q_i / g["outer_ring_to_housing_W_per_K"]
    rise_b = rise_o + q_i / g["balls_to_outer_ring_W_per_K"]
    rise_i = rise_b + q_i / g["inner_ring_to_balls_W_per_K"]
    rise_s = 0.3 * P / g["sleeve_to_rotor_W_per_K"]
    np.testing.assert_allclose(net.steady_rise_K(P, 0.0),
                               [rise_s, rise_i, rise_b, rise_o, rise_h], rtol=1e-12)


def test_first_time_constant_of_the_integrated_network_within_one_percent():
    net = _network()
    tau = net.time_constants_s()
    assert tau[0] > 2.0 * tau[1]  # a slowest mode that a late decay shows alone
    # The sleeve and the rotor body are a network of their own (the rub conducts nothing):
    # one node, τ = C_s / G_sa.
    assert np.min(np.abs(tau - 150.0 / 20.0)) < 1e-9 * 7.5
    # The kernels' rates from a heated state with the heat off: late in the decay every
    # bearing node's excess falls as exp(−t/τ₁).
    T0 = 300.0 + net.steady_rise_K(10.0, 30.0)
    sol = solve_ivp(_kernel_rhs(net, 0.0, 0.0), (0.0, 12.0 * tau[0]), T0, method="LSODA",
                    rtol=1e-11, atol=1e-13, dense_output=True)
    t1, t2 = 8.0 * tau[0], 12.0 * tau[0]
    for node in range(1, 5):
        e1, e2 = sol.sol(t1)[node] - 300.0, sol.sol(t2)[node] - 300.0
        measured = (t2 - t1) / math.log(e1 / e2)
        assert measured == pytest.approx(tau[0], rel=0.01), L.THERMAL_NODES[node]


def test_first_time_constant_of_two_nodes_by_hand():
    # Tie the sleeve off and make the rings and balls tiny: the housing alone between a
    # large conductance to the outer ring and its own to the frame, τ₁ → C_h / G_ha (plus the
    # small nodes' share of the heat capacity, under 0.1 % here).
    net = _network(inner_ring_heat_capacity_J_per_K=1e-3, balls_heat_capacity_J_per_K=1e-3,
                   outer_ring_heat_capacity_J_per_K=1e-3, sleeve_heat_capacity_J_per_K=1e-3)
    assert net.time_constants_s()[0] == pytest.approx(500.0 / 8.0, rel=1e-3)


def test_uniform_heating_scales_the_bearing_and_opens_the_clearance_by_hand():
    cfg = _case()
    net = thermal.networks(cfg)[0]
    p = net.kernel_block()
    y = np.zeros(L.N_TH_STATE)
    y[:5] = 300.0 + 50.0
    dc, dAr, dAa, dSG, approach = thermal_growth(y, 0, p, 0)
    # Every part 50 K hotter and of one steel: the bearing only scales (no preload), and the
    # gap between sleeve and bore, c, grows as c does: α ΔT c.
    assert abs(approach) < 1e-15
    from rotordrop.bearing.loads import row_forces_per_ball

    row_p = stations(cfg)[0].bearing.row.kernel_params
    assert row_forces_per_ball(0.0, 0.0, row_p, 0, 0.0, dAr, dAa, dSG)[2] < 1e-6  # N
    c = stations(cfg)[0].clearance_m
    assert dc == pytest.approx(12e-6 * 50.0 * c, rel=1e-9)


def test_a_hotter_inner_ring_preloads_the_pair_by_hand():
    cfg = _case()
    net = thermal.networks(cfg)[0]
    row = stations(cfg)[0].bearing.row
    y = np.zeros(L.N_TH_STATE)
    y[:5] = 300.0
    y[1] += 10.0  # the inner ring alone
    dc, _, _, _, approach = thermal_growth(y, 0, net.kernel_block(), 0)
    D, a0 = row.ball_diameter_m, row.free_contact_angle_rad
    fi, fo = row.inner_conformity, row.outer_conformity
    rho_i = 0.5 * row.pitch_diameter_m + (fi - 0.5) * D * math.cos(a0)
    sg = (fi + fo - 1.0) * D
    alpha = 12e-6
    hand = alpha * 10.0 * (rho_i * math.cos(a0) + 0.5 * sg * math.sin(a0) ** 2 - fi * D)
    assert approach == pytest.approx(hand, rel=1e-12)
    assert approach > 0.0  # the inner ring hotter: the pair tightens
    bore = 0.5 * cfg.machine.rotor.journal_diameter_m + stations(cfg)[0].clearance_m
    assert dc == pytest.approx(alpha * 10.0 * bore, rel=1e-9)
    # The growth switched off: neither feeds back.
    off = thermal.networks(_case(thermal_growth=False))[0].kernel_block()
    assert thermal_growth(y, 0, off, 0) == (0.0, 0.0, 0.0, 0.0, 0.0)


def _growth(net: thermal.Network, rises: dict[str, float]):
    y = np.zeros(L.N_TH_STATE)
    y[:5] = net.ambient_K
    for node, dt in rises.items():
        y[L.THERMAL_NODES.index(node)] += dt
    return thermal_growth(y, 0, net.kernel_block(), 0)


@pytest.mark.parametrize("rises", [{"inner_ring": 40.0}, {"balls": 60.0},
                                   {"inner_ring": 60.0, "balls": 80.0, "outer_ring": 10.0}])
def test_the_rows_grown_geometry_preloads_every_ball_by_the_approach(rises):
    from rotordrop.bearing.loads import pair_forces, row_forces_per_ball, row_forces_sjovall

    cfg = _case()
    net = thermal.networks(cfg)[0]
    row = stations(cfg)[0].bearing.row
    p = row.kernel_params
    _, dAr, dAa, dSG, approach = _growth(net, rises)
    assert approach > 1e-6  # micrometres: the regime the first-order shift got wrong
    # Unloaded, every ball sits at the grown geometry's deflection, which is the approach
    # to second order in (ΔA/S_G): the load model takes the geometry, not a linearisation.
    _, _, q_ball = row_forces_per_ball(0.0, 0.0, p, 0, 0.0, dAr, dAa, dSG)
    d = q_ball / row.load_deflection_constant
    assert d ** (2.0 / 3.0) == pytest.approx(approach, rel=5e-3)
    fr, fa, q = row_forces_sjovall(0.0, 0.0, p, 0, dAr, dAa, dSG)
    assert q == pytest.approx(q_ball, rel=1e-12) and abs(fr) < 1e-9 * fa
    # The pair's axial forces cancel, its radial force vanishes: a preload, no push.
    fn, fz, *_ = pair_forces(0.0, 0.0, p, 0, 0, dAr, dAa, dSG)
    assert abs(fn) < 1e-9 * fa and abs(fz) < 1e-9 * fa
    # Under a radial load the Sjövall procedure stays within its own band of the per-ball
    # sum (model.md §4.4: -6 ... +4 % in F_r), as without the growth.
    for dr in (2e-6, 1e-5, 4e-5):
        fr_s = row_forces_sjovall(dr, 0.0, p, 0, dAr, dAa, dSG)[0]
        fr_b = np.mean([row_forces_per_ball(dr, 0.0, p, 0, ph, dAr, dAa, dSG)[0]
                        for ph in np.linspace(0.0, 2 * np.pi / row.n_balls, 8, endpoint=False)])
        assert -0.07 < fr_s / fr_b - 1.0 < 0.05, (dr, fr_s, fr_b)
    # Zero growth leaves the row exactly as it was.
    assert row_forces_sjovall(1e-5, 2e-6, p, 0, 0.0, 0.0, 0.0) == row_forces_sjovall(1e-5, 2e-6,
                                                                                        p, 0)


@pytest.mark.parametrize("preset", ["sun2021", "sun2021_b"])
def test_heat_balance_of_a_drop_to_one_part_in_a_million(preset):
    res = rd.simulate(_case(preset, t_end=0.3))
    s = res.summary
    assert s["valid_result"], s["invalid_reasons"]
    bal = heat_balance(res.dataset, res.config)
    for name, (worst, _, q_in) in bal.items():
        assert q_in > 1.0, name  # the drop heats the station
        assert abs(worst) <= HEAT_BALANCE_TOLERANCE * q_in, name
    ds = res.dataset
    paths = sum(float(ds[f"energy_{k}"].values[-1]) for k in
                ("cylinder_friction", "axial_friction", "face_friction", "ring_friction",
                 "damping"))
    assert float(ds["heat_generated"].values[-1].sum()) == pytest.approx(paths, rel=1e-9)
    for st in stations(res.config):
        assert s[f"{st.name}_max_temperature_K"] > 300.0
        assert s[f"{st.name}_heat_generated_J"] == pytest.approx(
            float(ds["heat_generated"].values[-1, st.index]))
        assert s[f"{st.name}_hottest_node"] in L.THERMAL_NODES


def test_without_growth_the_dynamics_are_those_of_the_case_without_a_network():
    base = rd.load_preset("sun2021").with_overrides({"stop.t_end_s": 0.3})
    plain = rd.simulate(base)
    temps = rd.simulate(_case(t_end=0.3, thermal_growth=False))
    for key in ("max_normal_force_N", "n_radial_contacts", "energy_ring_friction_J",
                "max_contact_pressure_Pa"):
        assert temps.summary[key] == plain.summary[key], key
    assert np.all(temps.dataset["thermal_approach"].values == 0.0)
    assert "temperature_balls" not in plain.dataset.variables
    assert "radial_clearance" not in plain.dataset.variables


def test_growth_feeds_back_into_the_ring_drag():
    # Balls that grow ten times as fast as steel: the pair's preload rises as they heat, and
    # so does the ring friction it drives (Palmgren's load term).
    hot = rd.simulate(_case(t_end=0.3, ball_expansion_per_K=1.2e-4))
    cold = rd.simulate(_case(t_end=0.3, thermal_growth=False))
    assert hot.summary["valid_result"], hot.summary["invalid_reasons"]
    assert hot.summary["max_thermal_approach_m"] > 5.0 * cold.summary["max_thermal_approach_m"]
    assert hot.summary["energy_ring_friction_J"] != cold.summary["energy_ring_friction_J"]


def test_a_clearance_grown_shut_is_out_of_the_model_range_with_its_time():
    # A sleeve that grows a thousand times as fast as steel closes the 0.19 mm gap.
    res = rd.simulate(_case(t_end=0.3, sleeve_expansion_per_K=1e-2, sliding_heat_to_sleeve=1.0))
    s = res.summary
    assert s["min_radial_clearance_m"] < 0.0
    t_closed = float(res.dataset["time"].values[np.argmax(
        res.dataset["radial_clearance"].values[:, 0] <= 0.0)])
    assert 0.0 < s["first_out_of_validity_s"] <= t_closed + 1e-3
    assert s["clearance_closed_s"] == t_closed
    from rotordrop.analysis.report import run_report_html
    from rotordrop.analysis.summary import validity_warnings

    lines = validity_warnings(s, res.config)
    assert any(f"clearance grew shut at t = {t_closed:.4g} s" in ln for ln in lines), lines
    assert "clearance grew shut at t = " in run_report_html(res)


def test_max_temperature_limit_is_a_criterion_of_the_verdict():
    res = rd.simulate(_case(t_end=0.3).with_overrides(
        {"analysis.limits.max_temperature_K": "27 degC"}))
    s = res.summary
    assert s["limit_max_temperature_K"] == pytest.approx(300.15)
    assert s["limit_max_temperature_K_value"] == s["max_temperature_K"]
    assert s["limit_max_temperature_K_pass"] == (s["max_temperature_K"] <= 300.15)


def test_inputs_are_checked_with_the_key_value_and_what_is_allowed():
    cfg = rd.load_preset("sun2021")
    with pytest.raises(ConfigError, match=r"max_temperature_K.*needs the stations' thermal"):
        cfg.with_overrides({"analysis.limits.max_temperature_K": 400.0})
    with pytest.raises(ConfigError, match=r"rolling_heat_to_inner_ring.*exceed 1"):
        _case(rolling_heat_to_balls=0.8, rolling_heat_to_inner_ring=0.5)
    with pytest.raises(ConfigError, match=r"ambient_temperature_K.*not a temperature"):
        _case(ambient_temperature_K="20 m")
    b = rd.load_preset("sun2021_b")
    with pytest.raises(ConfigError, match=r"lower.thermal.*only the first station"):
        b.with_overrides({"machine.stations.lower.thermal": {}})
    assert _case(ambient_temperature_K="20 degC").machine.stations[0].thermal \
        .ambient_temperature_K == pytest.approx(293.15)


def test_estimates_are_positive_and_named():
    cfg = rd.load_preset("sun2021").with_overrides({"machine.stations.upper.thermal": {}})
    net = thermal.networks(cfg)[0]
    assert set(net.estimated) == set(thermal.NODE_CAPACITY_KEYS + thermal.CONDUCTANCE_KEYS)
    assert all(c > 0.0 for c in net.capacities_J_per_K)
    assert all(g > 0.0 for g in net.conductances_W_per_K)
    # The balls: the pair's 2 Z steel balls, by hand.
    row = stations(cfg)[0].bearing.row
    balls = 2 * row.n_balls * 7800.0 * 470.0 * math.pi * row.ball_diameter_m ** 3 / 6.0
    assert net.capacities_J_per_K[2] == pytest.approx(balls, rel=1e-12)


def test_a_network_is_part_of_the_case_id_and_has_no_schema_1_form():
    from rotordrop.config_v1 import downgrade
    from rotordrop.sweep.spec import case_id_of

    plain = rd.load_preset("sun2021")
    a, b = _case(), _case(housing_to_ambient_W_per_K=9.0)
    assert len({case_id_of(plain), case_id_of(a), case_id_of(b)}) == 3
    assert downgrade(a) is None and downgrade(plain) is not None
    # What changes no simulated number changes no id: the verdict's temperature limit.
    assert case_id_of(a.with_overrides({"analysis.limits.max_temperature_K": 400.0})) == \
        case_id_of(a)


def test_a_study_sweeps_a_network_value_and_reports_survival_by_it(tmp_path):
    from rotordrop.sweep import SweepSpec, load_sweep_table, sweep
    from rotordrop.sweep.report import sweep_report_html

    cfg = _case(t_end=0.05).with_overrides({"analysis.limits.max_temperature_K": 302.0})
    key = "machine.stations.upper.thermal.balls_heat_capacity_J_per_K"
    sweep(cfg, SweepSpec(grid={key: [30.0, 120.0]}), "serial", out_dir=tmp_path / "s",
          write_runs=False)
    df = load_sweep_table(tmp_path / "s").sort_values(key)
    assert list(df[key]) == [30.0, 120.0] and (df["status"] == "ok").all()
    # Lighter balls heat faster under the same heat.
    assert df["max_temperature_balls_K"].iloc[0] > df["max_temperature_balls_K"].iloc[1]
    text = sweep_report_html(tmp_path / "s")
    assert "Does the bearing survive? By " in text and "hottest temperature [°C]" in text


@pytest.mark.parametrize("seed", range(4))
def test_randomised_drops_with_networks_are_valid_and_balance_their_heat(seed):
    rng = np.random.default_rng(9100 + seed)
    preset = ("sun2021", "sun2021_b")[seed % 2]
    f_b = float(rng.uniform(0.0, 1.0))
    over = {"sliding_heat_to_sleeve": float(rng.uniform(0.0, 1.0)),
            "rolling_heat_to_balls": f_b,
            "rolling_heat_to_inner_ring": float(rng.uniform(0.0, 1.0 - f_b)),
            "ball_expansion_per_K": float(rng.uniform(3e-6, 6e-5)),
            "ring_expansion_per_K": float(rng.uniform(1e-5, 3e-5)),
            "sleeve_expansion_per_K": float(rng.uniform(1e-5, 3e-5)),
            "balls_heat_capacity_J_per_K": float(rng.uniform(5.0, 100.0)),
            "inner_ring_to_balls_W_per_K": float(rng.uniform(0.2, 20.0))}
    name = rd.load_preset(preset).machine.stations[0].name
    cfg = _case(preset, t_end=0.15, **over).with_overrides({
        f"machine.stations.{name}.bearing.friction_torque_coefficient":
            float(rng.uniform(0.05, 1.0))})
    res = rd.simulate(cfg)
    assert res.summary["valid_result"], (over, res.summary["invalid_reasons"])
    for name_, (worst, _, q_in) in heat_balance(res.dataset, res.config).items():
        assert abs(worst) <= HEAT_BALANCE_TOLERANCE * q_in, (name_, over)


def test_the_heat_checks_catch_a_broken_balance_and_a_node_below_ambient():
    from rotordrop.analysis.invariants import heat_balance_violations

    res = rd.simulate(_case(t_end=0.1))
    ds = res.dataset.load()
    assert heat_balance_violations(ds, res.config) == []
    leaky = ds.copy(deep=True)
    leaky["heat_to_ambient"][-5:, 0] += 1e-3 * float(ds["heat_generated"][-1, 0])
    reasons = heat_balance_violations(leaky, res.config)
    assert any("heat in − stored − out" in r for r in reasons), reasons
    cold = ds.copy(deep=True)
    cold["temperature_housing"][10, 0] = 300.0 - 0.5
    cold["heat_to_ambient"][10, 0] -= 0.5 * GIVEN["housing_heat_capacity_J_per_K"]  # balanced
    reasons = heat_balance_violations(cold, res.config)
    assert any("housing fell 0.5 K below the ambient" in r for r in reasons), reasons


def test_a_later_station_merges_its_table_over_the_first_and_a_switched_off_slot_rests():
    from rotordrop.models.rigid_5dof import layout as LB
    from rotordrop.models.rigid_5dof.rhs import evaluate_b
    from rotordrop.touchdown import pack

    b = rd.load_preset("sun2021_b").with_overrides(
        {"machine.stations.upper.thermal": {"ring_expansion_per_K": 2e-5}})
    c = b.with_overrides({"machine.stations.lower.thermal.ambient_temperature_K": "30 degC"})
    lower = c.machine.stations[1].thermal
    assert lower.ring_expansion_per_K == 2e-5 and lower.ambient_temperature_K == 303.15
    # Model B with its lower AB left out: the slot's network states do not move.
    one = rd.load_preset("sun2021").with_overrides({
        "machine.model": "rigid_5dof", "machine.stations.upper.thermal": {}})
    assert len(stations(one)) == 1
    y = pack.initial_state(one)
    p = pack.pack_parameters(one)
    mode = pack.initial_mode(y, p, 0.0, one.model)
    dy = np.full(y.size, np.nan)
    evaluate_b(0.0, y, mode, p, dy, np.zeros(L.N_OBS), np.zeros(L.N_WORK))
    lo = LB.TH_Y_B_K[1]
    assert np.all(dy[lo:lo + L.N_TH_STATE] == 0.0)
    assert np.all(np.isfinite(dy))


def test_a_studys_normal_spread_of_a_temperature_is_a_difference():
    from rotordrop.sweep.spec import Distribution

    key = "machine.stations.upper.thermal.ambient_temperature_K"
    d = Distribution.parse(key, "normal:20 degC:2 degC")
    assert (d.a, d.b) == (pytest.approx(293.15), pytest.approx(2.0))
    assert Distribution.parse(key, "normal:68 degF:3.6 degF").b == pytest.approx(2.0)
    assert Distribution.parse(key, "uniform:10 degC:30 degC").b == pytest.approx(303.15)


def test_an_insulated_network_has_no_steady_state_and_an_infinite_time_constant():
    net = _network(housing_to_ambient_W_per_K=0.0)
    with pytest.raises(ValueError, match="no steady state"):
        net.steady_rise_K(0.0, 10.0)
    tau = net.time_constants_s()
    assert np.isinf(tau[0]) and np.all(np.isfinite(tau[1:])) and np.all(tau[1:] > 0.0)
