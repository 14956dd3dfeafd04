"""Steps taken in coordinates turning with the spin (``solver.frame = "spin"``) solve the same
equations as steps in the inertial frame: the change of variables is exact, so at tight
tolerances the two agree to far below any metric's band (1 %), over randomised drops."""

import numpy as np
import pytest

import rotordrop as rd
from rotordrop.models.rigid_3dof.binding import WIRING
from rotordrop.models.rigid_5dof.binding import WIRING as WIRING_B
from rotordrop.solver.contract import wiring

TIGHT = {"solver.rtol": 1e-9, "solver.atol_position_m": 1e-13, "solver.atol_velocity_m_s": 1e-10,
         "solver.atol_angle_rad": 1e-10, "solver.atol_speed_rad_s": 1e-8}
KEYS = ("max_normal_force_N", "max_radial_deflection_m", "first_radial_contact_s",
        "final_spin_speed_rad_s", "final_inner_ring_speed_rad_s")


def _both_frames(cfg):
    """The case run in each frame, both valid, two integrations (not one twice: the steps
    differ), their summaries agreeing to 1e-4."""
    spin = rd.simulate(cfg.with_overrides({"solver.frame": "spin"}))
    inertial = rd.simulate(cfg.with_overrides({"solver.frame": "inertial"}))
    assert spin.is_valid and inertial.is_valid
    assert spin.summary["n_steps_accepted"] != inertial.summary["n_steps_accepted"]
    for k in KEYS:
        assert spin.summary[k] == pytest.approx(inertial.summary[k], rel=1e-4), k
    return spin, inertial


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spin_frame_agrees_with_the_inertial_frame(seed):
    rng = np.random.default_rng(seed)
    cfg = rd.load_preset("sun2021").with_overrides({
        **TIGHT, "stop.t_end_s": 0.03,
        "auxiliary_bearing.friction_torque_coefficient": float(rng.uniform(0.05, 2.0)),
        "machine.rotor.unbalance_phase_rad": float(rng.uniform(0.0, 2 * np.pi))})
    spin, inertial = _both_frames(cfg)
    assert spin.summary["n_radial_contacts"] == inertial.summary["n_radial_contacts"]
    # The series too, sample by sample: positions to 2e-8 m, 1e-4 of the clearance (the bounces
    # amplify the tolerance-level differences: 0.3-6 nm are seen).
    a = spin.dataset["x"].values.ravel()
    b = inertial.dataset["x"].values.ravel()
    assert a.shape == b.shape and np.max(np.abs(a - b)) < 2e-8, np.max(np.abs(a - b))


def test_model_b_in_the_spin_frame_agrees_with_the_inertial_frame():
    cfg = rd.load_preset("sun2021_b").with_overrides({**TIGHT, "stop.t_end_s": 0.02})
    spin, inertial = _both_frames(cfg)
    names = [v for v in ("x", "x0", "tilt_x") if v in spin.dataset]
    assert "x" in names
    for v in names:
        a, b = spin.dataset[v].values.ravel(), inertial.dataset[v].values.ravel()
        assert np.max(np.abs(a - b)) <= 1e-4 * np.max(np.abs(b)), v


def test_frame_pairs_of_the_models():
    # Model A: spin angle, then (x, y) and (vx, vy); model B: the spin angle and its pairs.
    assert WIRING.frame.tolist() == [6, 0, 1, 3, 4]
    assert WIRING_B.frame[0] == 10 and WIRING_B.frame.size % 2 == 1


def test_frame_pairs_must_be_distinct():
    with pytest.raises(ValueError, match="distinct"):
        wiring(reads=(0, 0, 0, 0), peak_obs=(), contact_events=(), channels=(), validity=(),
               frame=(0, ((0, 1),)))


def test_auto_turns_with_the_spin_only_where_it_makes_the_whirl_steady():
    from rotordrop.solver.layout import SV_FRAC, SV_FRAME, SV_HMAX_CONTACT
    from rotordrop.touchdown.pack import solver_vector, step_policy

    vertical = rd.load_preset("sun2021_b")
    horizontal = vertical.with_overrides({"machine.gravity_direction": [0.0, -1.0, 0.0]})
    assert vertical.solver.frame == "auto" and vertical.solver.max_step_contact_s is None
    assert step_policy(vertical) == ("spin", 1e-3, 0.5)
    assert step_policy(horizontal) == ("inertial", 1e-4, 0.1)  # the former policy, bit for bit
    assert step_policy(rd.load_preset("sun2021")) == ("spin", 1e-3, 0.5)
    assert step_policy(rd.load_preset("sun2021_flexible"))[0] == "inertial"  # modes do not turn
    forced = horizontal.with_overrides({"solver.frame": "spin", "solver.contact_period_fraction": 0.3})
    assert step_policy(forced) == ("spin", 1e-3, 0.3)
    for cfg in (vertical, horizontal, forced):
        frame, h, fraction = step_policy(cfg)
        sv = solver_vector(cfg)
        assert (sv[SV_FRAME], sv[SV_HMAX_CONTACT], sv[SV_FRAC]) == (frame == "spin", h, fraction)


def test_a_stored_case_from_before_the_frame_says_it_ran_inertial():
    """A full dump (a run file's or a study's stored case) without ``solver.frame`` ran in the
    inertial frame; a sparse case (a preset's parameters, a case file) gets today's default."""
    import json

    from rotordrop.casefile import config_from_data

    cfg = rd.load_preset("sun2021").with_overrides({"solver.max_step_contact_s": 1e-4,
                                                    "solver.contact_period_fraction": 0.1})
    dump = json.loads(cfg.model_dump_json())
    del dump["solver"]["frame"]
    assert config_from_data(dump).solver.frame == "inertial"
    assert config_from_data(dump).solver.max_step_contact_s == 1e-4
    sparse = {**dump, "solver": {"rtol": 1e-7}}  # what a preset's parameters look like
    assert config_from_data(sparse).solver.frame == "auto"
    assert config_from_data(sparse).solver.max_step_contact_s is None
    with_frame = json.loads(cfg.with_overrides({"solver.frame": "spin"}).model_dump_json())
    assert config_from_data(with_frame).solver.frame == "spin"
