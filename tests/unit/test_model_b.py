"""Model B (the free 5-DOF rotor, model.md Eq. 2.3) against analytic cases and model A."""

import numpy as np
import pytest
from scipy.integrate import quad

from rotordrop import load_preset, simulate
from rotordrop.bearing import BearingPair


@pytest.fixture(scope="module")
def base_b():
    return load_preset("sun2021_b")


def _free(cfg, **over):
    """No contact: wide clearances, an axial gap the rotor never reaches, 50 ms."""
    o = {"geometry.radial_clearance_m": 5e-3, "lower_bearing.radial_clearance_m": 5e-3,
         "geometry.axial_gap_m": 1.0, "stop.t_end_s": 0.05, "stop.stop_on_backward_whirl": False,
         "solver.rtol": 1e-10, "solver.atol_position_m": 1e-15, "solver.atol_velocity_m_s": 1e-12,
         "rotor.static_unbalance_kg_m": 0.0, "rotor.couple_unbalance_kg_m2": 0.0}
    o.update(over)
    return cfg.with_overrides(o)


def _tilt(ds):
    """φ = ψ_y − i ψ_x, the complex tilt (model.md §2.1)."""
    return ds.tilt_y.values - 1j * ds.tilt_x.values


def test_free_conical_whirl_frequencies(base_b):
    """J_d φ̈ − i J_p Ω φ̇ = 0: forward conical whirl at λ = J_p Ω / J_d, backward at 0.

    An initial tilt rate w0 gives φ = w0 (e^{iλt} − 1)/(iλ): a circle traversed at λ around a
    fixed (zero-frequency, backward) offset.
    """
    w0 = 1e-3
    cfg = _free(base_b, **{"initial_state.tilt_rate_y_rad_s": w0})
    res = simulate(cfg)
    r = cfg.machine.rotor
    W = cfg.initial_state.spin_speed_rad_s
    lam = r.polar_inertia_kg_m2 * W / r.transverse_inertia_kg_m2
    t = res.dataset.time.values
    phi = w0 * (np.exp(1j * lam * t) - 1.0) / (1j * lam)
    assert np.max(np.abs(_tilt(res.dataset) - phi)) < 1e-7 * w0 / lam
    # The centre of mass stays put (no force), and the upper AB point follows h φ.
    assert np.max(np.abs(res.dataset.x0.values)) < 1e-15
    up = res.dataset.sel(station="upper")
    h = cfg.machine.stations[0].height_m
    assert np.max(np.abs(up.x.values + 1j * up.y.values - h * phi)) < 1e-7 * h * w0 / lam


def test_free_cylindrical_motion_is_a_translation(base_b):
    """A free rigid body pushed sideways translates uniformly (cylindrical whirl frequency 0)."""
    cfg = _free(base_b, **{"initial_state.vx_m_s": 0.01, "initial_state.vy_m_s": -0.02})
    res = simulate(cfg)
    ds = res.dataset
    t = ds.time.values
    assert np.allclose(ds.x0.values, 0.01 * t, atol=1e-14)
    assert np.allclose(ds.y0.values, -0.02 * t, atol=1e-14)
    assert np.allclose(ds.x.sel(station="upper").values, ds.x.sel(station="lower").values,
                       atol=1e-14)  # no tilt
    assert np.max(np.abs(ds.tilt_x.values)) < 1e-15


def test_unbalance_response_static_and_couple(base_b):
    """Static unbalance m e at G: x0 + i y0 = e(1 − e^{iΩt}) + i e Ω t (from rest);
    couple unbalance U_c: φ = A[e^{iΩt} − (1 − Ω/λ) − (Ω/λ) e^{iλt}], A = U_c/(J_p − J_d)."""
    me, Uc = 4e-3, 2e-3
    cfg = _free(base_b, **{"rotor.static_unbalance_kg_m": me, "rotor.couple_unbalance_kg_m2": Uc})
    res = simulate(cfg)
    ds = res.dataset
    r = cfg.machine.rotor
    W = cfg.initial_state.spin_speed_rad_s
    t = ds.time.values
    e = me / r.mass_kg
    z0 = e * (1 - np.exp(1j * W * t)) + 1j * e * W * t
    assert np.max(np.abs(ds.x0.values + 1j * ds.y0.values - z0)) < 1e-6 * e * W * t[-1]
    lam = r.polar_inertia_kg_m2 * W / r.transverse_inertia_kg_m2
    A = Uc / (r.polar_inertia_kg_m2 - r.transverse_inertia_kg_m2)
    phi = A * (np.exp(1j * W * t) - (1 - W / lam) - (W / lam) * np.exp(1j * lam * t))
    assert np.max(np.abs(_tilt(ds) - phi)) < 1e-6 * abs(A) * W / lam


def _potential(pair, delta):
    f = lambda s: pair.forces(s, 0.0)[0]  # noqa: E731
    return quad(f, 0.0, delta, epsabs=0, epsrel=1e-12, limit=200)[0] if delta > 0 else 0.0


@pytest.mark.parametrize("which", ["upper", "lower"])
def test_energy_conserved_with_contact_at_either_bearing(base_b, which):
    """μ = c_Tf = c_d = 0 and no unbalance: kinetic + bearing potential is constant to 1e-6
    over 50 ms of impacts at the upper or the lower AB (the other one far away)."""
    gaps = {"upper": {"lower_bearing.radial_clearance_m": 5e-3},
            "lower": {"geometry.radial_clearance_m": 5e-3, "lower_bearing.radial_clearance_m": 0.19e-3}}
    cfg = base_b.with_overrides({**gaps[which],
        "friction.coefficient": 0.0, "auxiliary_bearing.friction_torque_coefficient": 0.0,
        "damping.coefficient_s": 0.0, "rotor.static_unbalance_kg_m": 0.0,
        "rotor.couple_unbalance_kg_m2": 0.0, "geometry.axial_gap_m": 1.0,
        "initial_state.vx_m_s": 0.05, "stop.t_end_s": 0.05, "stop.stop_on_backward_whirl": False,
        "solver.rtol": 1e-9, "solver.atol_position_m": 1e-14, "solver.atol_velocity_m_s": 1e-11,
    })
    res = simulate(cfg)
    ds = res.dataset
    n = res.summary[f"{which}_n_radial_contacts"]
    assert n >= 3
    # Contacts at the lower AB alone are contacts of the rotor (the invariants count every
    # station's), so the run is valid.
    assert res.is_valid, res.summary["invalid_reasons"]
    r = cfg.machine.rotor
    kin = (0.5 * r.mass_kg * (ds.vx0.values**2 + ds.vy0.values**2)
           + 0.5 * r.transverse_inertia_kg_m2 * (ds.tilt_rate_x.values**2 + ds.tilt_rate_y.values**2))
    pair = BearingPair(cfg.machine.stations[0].bearing.row)
    defl = ds.radial_deflection.sel(station=which)
    V = np.array([_potential(pair, d) for d in defl.values[::10]])
    E = kin[::10] + V
    assert np.max(np.abs(E / E[0] - 1)) < 1e-6


def test_symmetric_rotor_with_static_unbalance_moves_cylindrically(base_b):
    """Identical ABs at equal distances and static unbalance only: both AB points trace the same
    orbit (no tilt), through the impacts. The end face is kept open: its axial load would change
    the upper AB's radial stiffness (combined loading) and break the symmetry. The cylindrical
    motion of a free rotor is not stable against a conical disturbance, so round-off grows in
    time: 0.25 s, about 20 impacts, stays symmetric to 1e-6 of the clearance."""
    cfg = base_b.with_overrides({"rotor.couple_unbalance_kg_m2": 0.0, "stop.t_end_s": 0.25,
                                 "rotor.static_unbalance_kg_m": 8e-3, "geometry.axial_gap_m": 1.0})
    res = simulate(cfg)
    ds = res.dataset
    assert res.summary["n_radial_contacts"] >= 2
    c = cfg.machine.stations[0].radial_clearance_m
    up, low = ds.sel(station="upper"), ds.sel(station="lower")
    assert np.max(np.abs(up.x.values - low.x.values)) < 1e-6 * c
    assert np.max(np.abs(up.y.values - low.y.values)) < 1e-6 * c
    assert np.max(np.abs(up.normal_force.values - low.normal_force.values)) < 1e-6 * float(
        up.normal_force.max())


def test_model_b_with_the_centre_held_reproduces_model_a(preset):
    """Lower AB off and the centre of mass held laterally: model B is model A (0.5 s, c_Tf 0.1)."""
    a_cfg = preset.with_overrides({"stop.t_end_s": 0.5})
    b_cfg = a_cfg.with_overrides({"model": "B", "rotor.center_of_mass_fixed": True})
    a, b = simulate(a_cfg).summary, simulate(b_cfg).summary
    for k in ("max_normal_force_N", "max_radial_deflection_m", "first_radial_contact_s",
              "first_axial_contact_s", "final_spin_speed_rad_s", "final_inner_ring_speed_rad_s",
              "whirl_speed_all_mean_rad_s"):
        assert b[k] == pytest.approx(a[k], rel=0.01), k
    assert b["max_normal_force_by_window_N"][0] == pytest.approx(
        a["max_normal_force_by_window_N"][0], rel=0.01)


def test_model_b_config_errors(preset):
    from rotordrop.casefile import ConfigError
    from rotordrop.cases import build_config

    base = preset.model_dump()
    with pytest.raises(ConfigError, match="needs model = 'B'"):
        build_config(base, overrides={"lower_bearing.enabled": True})
    with pytest.raises(ConfigError, match="lower_bearing_distance_m"):
        build_config(base, overrides={"model": "B", "lower_bearing.enabled": True})
    with pytest.raises(ConfigError, match="torque"):
        build_config(base, overrides={"model": "B", "friction.end_face": "lateral"})
