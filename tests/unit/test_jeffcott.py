"""The toy model of docs/architecture.md: a Jeffcott rotor on one station, run by the generic
integrator through the registry."""

from __future__ import annotations

import numpy as np
import pytest

from rotordrop.models import get_model
from rotordrop.models.jeffcott import ST_FIRST_CONTACT, ST_ONSETS, parameters, simulate
from rotordrop.models.jeffcott import kernel as K
from rotordrop.solver.layout import (
    LG_OFF,
    LG_ON,
    ST_EVENTS,
    ST_FN_MAX,
    ST_STATUS,
    ST_T_CONTACT,
    STATUS_RUNNING,
)

M, KS, ZETA = 10.0, 1e5, 0.2  # ω_n = 100 rad/s
OMEGA, U = 150.0, 1e-4


def _p(**kw):
    c = 2.0 * ZETA * np.sqrt(KS * M)
    base = dict(mass_kg=M, stiffness_N_m=KS, damping_N_s_m=c, unbalance_kg_m=U,
                spin_speed_rad_s=OMEGA, clearance_m=1.0, contact_stiffness_N_m=1e8,
                contact_damping_s=1e-5, friction_coefficient=0.1, journal_radius_m=0.02)
    return parameters(**(base | kw))


def test_registered():
    assert get_model("jeffcott").tag.name == "jeffcott"


def test_free_orbit_is_the_closed_form():
    # Far from the ring: the steady orbit is a circle of radius U Ω² / |k − m Ω² + i c Ω|.
    s = simulate(_p(), 2.0, dt_out_s=1e-4)
    c = 2.0 * ZETA * np.sqrt(KS * M)
    amp = U * OMEGA**2 / abs(KS - M * OMEGA**2 + 1j * c * OMEGA)
    late = s.t > 1.5  # transients decay as exp(−ζ ω_n t) = exp(−20 t): 1e-13 by then
    r = np.hypot(s.y[late, K.S_X], s.y[late, K.S_Y])
    assert np.max(np.abs(r / amp - 1.0)) < 1e-6
    assert s.stats[ST_ONSETS] == 0 and s.stats[ST_EVENTS] == 0
    assert s.stats[ST_FIRST_CONTACT] == -1.0  # never


def test_rub_contacts_agree_with_the_geometry():
    amp = U * OMEGA**2 / abs(KS - M * OMEGA**2)
    s = simulate(_p(clearance_m=0.5 * amp), 0.5, dt_out_s=1e-5)
    assert s.status == STATUS_RUNNING and s.stats[ST_STATUS] == 0
    n = int(s.stats[ST_ONSETS])
    assert n > 0 and s.stats[ST_FIRST_CONTACT] > 0.0
    # The flag at every sample says what the geometry says, and the ring only pushes.
    r = s.o[:, K.O_R]
    flag = s.mode[:, K.MD_CONTACT] == 1
    assert np.all(r[flag] >= 0.5 * amp * (1 - 1e-9))
    assert np.all(r[~flag] <= 0.5 * amp * (1 + 1e-9))
    assert np.all(s.o[:, K.O_FN] >= 0.0) and np.all(s.o[~flag, K.O_FN] == 0.0)
    # Every onset is one row of the contact log, in time order, each ending after it began.
    assert s.log.shape[0] == n
    assert np.all(np.diff(s.log[:, LG_ON]) > 0)
    ended = ~np.isnan(s.log[:, LG_OFF])
    assert np.all(s.log[ended, LG_OFF] >= s.log[ended, LG_ON])
    # Friction only dissipates; the force the integrator watches is the normal force, and the
    # time it counts in contact is the contacts' own.
    on = s.o[:, K.O_FN] > 0.0
    assert np.all(s.o[on, K.O_FF] * s.o[on, K.O_DV] <= 0.0) and np.any(s.o[on, K.O_FF] != 0.0)
    assert s.stats[ST_FN_MAX] >= s.o[:, K.O_FN].max() > 0.0
    assert s.peak[:, 0].max() >= s.o[:, K.O_FN].max()
    logged = np.nansum(np.where(ended, s.log[:, LG_OFF], s.t_end) - s.log[:, LG_ON])
    assert s.stats[ST_T_CONTACT] == pytest.approx(logged, rel=0.05)


def test_a_start_in_contact_is_a_contact_at_zero():
    from rotordrop.models.jeffcott import MODEL, MODEL_STATS0
    from rotordrop.solver.run import solve

    amp = U * OMEGA**2 / abs(KS - M * OMEGA**2)
    p = _p(clearance_m=0.5 * amp)
    s = solve(MODEL.tag, [0.6 * amp, 0.0, 0.0, 0.0, 0.0], [1, 1], p, 0.01, n_obs=K.N_OBS,
              n_event=K.N_EVENT, n_work=1, model_stats=MODEL_STATS0, n_error_states=4,
              h_max=1e-4)
    assert s.stats[ST_ONSETS] >= 1
    assert s.log[0, LG_ON] == 0.0


def test_ring_friction_opposes_the_journal_surface():
    # In contact, sliding forward (dv > 0): the friction the ring puts on the rotor has a
    # tangential component against the sliding, and none along the normal.
    amp = U * OMEGA**2 / abs(KS - M * OMEGA**2)
    y = np.array([1.01 * 0.5 * amp, 0.0, 0.0, 0.0, 0.0])
    mode = np.array([1, 1], dtype=np.int64)
    dy = {}
    o = np.zeros(K.N_OBS)
    for mu in (0.0, 0.3):
        d = np.zeros(K.N_STATE)
        K.rhs(0.0, y, mode, _p(clearance_m=0.5 * amp, friction_coefficient=mu), d, o,
              np.zeros(1))
        dy[mu] = d
    assert o[K.O_DV] > 0.0 and o[K.O_FN] > 0.0
    extra = (dy[0.3] - dy[0.0]) * M  # the friction force on the rotor
    n = y[:2] / np.hypot(*y[:2])
    t = np.array([-n[1], n[0]])
    assert extra[K.S_VX:K.S_VY + 1] @ t == pytest.approx(-0.3 * o[K.O_FN], rel=1e-12)
    assert abs(extra[K.S_VX:K.S_VY + 1] @ n) < 1e-9 * o[K.O_FN]
