"""The generic integrator on problems with known solutions: the order of the method, the
dense output between steps, and event times (SciPy's and diffrax's own tests check the same)."""

from __future__ import annotations

import numpy as np
import pytest

from rotordrop.models import canonical_name, get_model
from rotordrop.solver.contract import ModelTag, bind
from rotordrop.solver.layout import ST_ACC, ST_EVENTS, ST_REJ
from rotordrop.solver.run import solve

from . import analytic_models as am

OMEGA = 2.0 * np.pi
G, E, Z0 = 9.81, 0.8, 1.0


def _oscillator(h: float, t_end: float = 1.0, dt_out: float = 0.01):
    # A tolerance this loose accepts every step at the cap: the steps are h, as for a fixed-step
    # method, and the error is the method's own.
    return solve(am.OSCILLATOR, [1.0, 0.0], [0], np.array([OMEGA]), t_end,
                 n_obs=am.N_OBS, n_event=1, model_stats=np.zeros(am.N_MODEL_STATS), rtol=1e3, atol=1e3,
                 h_max=h, first_step=h, dt_out=dt_out)


def test_global_error_is_fifth_order():
    hs = (0.05, 0.025, 0.0125)
    err = []
    for h in hs:
        s = _oscillator(h)
        assert s.stats[ST_REJ] == 0
        assert s.stats[ST_ACC] == pytest.approx(1.0 / h, abs=1)
        err.append(abs(s.y_end[0] - np.cos(OMEGA)) + abs(s.y_end[1] + OMEGA * np.sin(OMEGA)) / OMEGA)
    orders = np.log2(np.array(err[:-1]) / np.array(err[1:]))
    assert np.all((orders > 4.7) & (orders < 5.4)), orders


def test_dense_output_between_steps():
    # Samples every 0.01 s fall inside steps of 0.05 s: they come from the continuous extension,
    # whose error is of the same order as the step's (fourth-order interpolant, O(h^5) local).
    e = []
    for h in (0.05, 0.025):
        s = _oscillator(h)
        e.append(np.max(np.abs(s.y[:, 0] - np.cos(OMEGA * s.t))))
    assert e[0] < 1e-5
    assert e[0] / e[1] > 2**4
    # The peak-hold channel |x| holds the largest |x| since the last sample: never below the
    # sample, and the amplitude 1 at the turning points.
    assert np.all(s.peak[:, 0] >= np.abs(s.y[:, 0]) - 1e-15)
    assert s.peak[:, 0].max() == pytest.approx(1.0, abs=1e-9)


def _ball(t_end: float):
    return solve(am.BALL, [Z0, 0.0], [0], np.array([G, E]), t_end, n_obs=am.N_OBS,
                 n_event=1, model_stats=np.zeros(am.N_MODEL_STATS), rtol=1e-10, atol=1e-12, h_max=0.01,
                 dt_out=1e-3)


def test_bouncing_ball_event_times():
    s = _ball(3.0)
    exact = am.bounce_times(Z0, G, E, 200)
    n = int(s.stats[am.ST_BOUNCES])
    assert n == int(np.sum(exact < 3.0))  # every impact found, none twice
    assert s.stats[ST_EVENTS] == n
    got = s.stats[am.ST_BOUNCES + 1 : am.ST_BOUNCES + 1 + min(n, am.N_BOUNCE_TIMES)]
    assert np.max(np.abs(got - exact[: got.size])) < 1e-12


def test_dense_output_is_exact_for_free_flight():
    # Between impacts the height is a parabola, which the fifth-order step and its fourth-order
    # continuous extension reproduce to rounding.
    s = _ball(1.5)
    t_imp = am.bounce_times(Z0, G, E, 20)
    k = np.searchsorted(t_imp, s.t, side="right")  # impacts before each sample
    t0 = np.where(k == 0, 0.0, t_imp[np.maximum(k - 1, 0)])
    v0 = np.where(k == 0, 0.0, E**k * G * t_imp[0])
    z0 = np.where(k == 0, Z0, 0.0)
    z = z0 + v0 * (s.t - t0) - 0.5 * G * (s.t - t0) ** 2
    assert np.max(np.abs(s.y[:, 0] - z)) < 1e-12


def test_registry_names_and_aliases():
    assert canonical_name("A") == "rigid_3dof"
    assert canonical_name("B") == "rigid_5dof"
    assert get_model("A") is get_model("rigid_3dof")
    assert get_model("rigid_5dof").wiring.valid_obs.size == 2
    with pytest.raises(ValueError, match=r"unknown model 'C'.*rigid_3dof"):
        canonical_name("C")


def test_bind_needs_the_whole_contract():
    with pytest.raises(TypeError, match=r"missing.*settle"):
        bind(ModelTag("incomplete"), am.WIRING, rhs=am.ball_rhs, events=am.ball_events,
             event_rates=am.no_rates, event_scales=am.no_scales, apply_event=am.ball_bounce,
             turn_slip=am.no_turn)


def test_case_files_take_the_registry_names():
    import rotordrop as rd
    from rotordrop.sweep.spec import case_id_of

    base = rd.load_preset("sun2021")
    by_name = base.with_overrides({"model": "rigid_5dof"})
    by_letter = base.with_overrides({"model": "B"})
    assert by_name.model == "rigid_5dof"
    assert case_id_of(by_name) == case_id_of(by_letter)  # the name given does not change the hash


def test_an_edited_model_is_a_new_model(tmp_path):
    from rotordrop.solver.contract import code_digest, wiring

    src = tmp_path / "user_model.py"
    src.write_text("def rhs(t, y, mode, p, dy, o, work):\n    dy[0] = -y[0]\n")
    import importlib.util

    def load():
        spec = importlib.util.spec_from_file_location("user_model", src)
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        return {"rhs": mod.rhs}

    d0 = code_digest(load(), am.WIRING)
    assert code_digest(load(), am.WIRING) == d0
    src.write_text("def rhs(t, y, mode, p, dy, o, work):\n    dy[0] = -2.0 * y[0]\n")
    assert code_digest(load(), am.WIRING) != d0  # its source changed
    other = wiring(reads=(0, 1, 2, 3), peak_obs=(0,), contact_events=(), channels=(),
                   validity=((am.O_VALID, am.ST_VALID),))
    assert code_digest(load(), other) != code_digest(load(), am.WIRING)  # its wiring changed


def test_a_name_is_one_model_per_process():
    functions = dict(rhs=am.ball_rhs, events=am.ball_events, event_rates=am.no_rates,
                     event_scales=am.no_scales, apply_event=am.ball_bounce, turn_slip=am.no_turn,
                     settle=am.no_settle)
    again = ModelTag("test_bouncing_ball")
    bind(again, am.WIRING, **functions)  # the same code: the same model
    assert again.numba_type is am.BALL.numba_type
    with pytest.raises(TypeError, match="bound already with other code"):
        bind(ModelTag("test_bouncing_ball"), am.WIRING, **(functions | {"rhs": am.oscillator_rhs}))


def test_contact_events_log_and_peaks_on_a_spring_floor():
    # A lossless contact: every contact is the same half swing, known in closed form. Its
    # onset and end are located events, its peak force a located peak, its length the
    # integrator's counted contact time, and the step cap keeps the steps inside it short.
    from rotordrop.solver.layout import (
        LG_OFF,
        LG_ON,
        LG_PEAK,
        LG_T_PEAK,
        ST_FN_MAX,
        ST_REPAIRS,
        ST_T_CONTACT,
    )

    z0, w2 = 0.05, 1e6  # a 1 kHz floor
    s = solve(am.SPRING_BALL, [z0, 0.0], [0], np.array([G, w2, z0]), 1.0, n_obs=am.N_OBS,
              n_event=1, model_stats=np.zeros(2), rtol=1e-10, atol=1e-13, h_max=1e-3,
              dt_out=1e-3, contact_fraction=0.05)
    on, off, f_peak, t_peak = am.spring_contacts(z0, G, w2, 10)
    n = int(s.stats[am.ST_ONSETS])
    k = int(np.sum(on < 1.0))
    assert n == k == s.log.shape[0] and s.stats[ST_REPAIRS] == 0
    assert np.max(np.abs(s.log[:, LG_ON] - on[:k])) < 1e-9
    ended = ~np.isnan(s.log[:, LG_OFF])
    assert np.max(np.abs(s.log[ended, LG_OFF] - off[:k][ended])) < 1e-9
    assert np.max(np.abs(s.log[:, LG_PEAK] / f_peak[:k] - 1.0)) < 1e-6
    assert np.max(np.abs(s.log[:, LG_T_PEAK] - t_peak[:k])) < 1e-5 * (off[0] - on[0])
    assert s.stats[ST_FN_MAX] == pytest.approx(f_peak[0], rel=1e-6)
    # The peak of a 1 ms pulse between 1 ms samples is still held by the peak channel.
    assert s.peak[:, 0].max() == pytest.approx(f_peak[0], rel=1e-6)
    # The counted contact time is that of the steps that end in contact: each contact's first
    # and last step can be counted whole or not at all, so it is exact to a step per contact.
    inside = np.minimum(off[:k], 1.0) - on[:k]
    assert abs(s.stats[ST_T_CONTACT] - inside.sum()) <= k * 1e-3
