"""The toy model of docs/architecture.md: a Jeffcott rotor on one station, run by the generic
integrator through the registry."""

from __future__ import annotations

import numpy as np

from rotordrop.models import get_model
from rotordrop.models.jeffcott import ST_FIRST_CONTACT, ST_ONSETS, parameters, simulate
from rotordrop.models.jeffcott import kernel as K
from rotordrop.solver.layout import LG_OFF, LG_ON, ST_EVENTS, ST_STATUS, STATUS_RUNNING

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
