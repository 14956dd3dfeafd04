"""Two analytic models for the generic integrator's tests, bound like any other model: a
linear oscillator (no events) and a bouncing ball (an impact event with restitution)."""

from __future__ import annotations

import numpy as np
from numba import njit

from rotordrop.solver.contract import ModelTag, bind, wiring
from rotordrop.solver.layout import N_SOLVER_STAT

# Observables of both: the contract's reads (period, in-contact, timed contact, force), the
# peak channel |x| and a validity flag.
O_PERIOD, O_IN, O_TIMED, O_FORCE, O_X, O_VALID = range(6)
N_OBS = 6
ST_VALID = N_SOLVER_STAT  # first-invalid time (never set: both stay valid)
ST_BOUNCES = N_SOLVER_STAT + 1  # bouncing ball: impacts so far, then their times
N_BOUNCE_TIMES = 64
N_MODEL_STATS = 2 + N_BOUNCE_TIMES

WIRING = wiring(reads=(O_PERIOD, O_IN, O_TIMED, O_FORCE), peak_obs=(O_X,), contact_events=(),
                channels=(), validity=((O_VALID, ST_VALID),))


@njit(cache=True)
def _observe(y, o):
    o[O_PERIOD] = 0.0
    o[O_IN] = 0.0
    o[O_TIMED] = 0.0
    o[O_FORCE] = 0.0
    o[O_X] = abs(y[0])
    o[O_VALID] = 1.0


@njit(cache=True)
def oscillator_rhs(t, y, mode, p, dy, o, work):
    """x'' = −ω² x with ω = p[0]."""
    dy[0] = y[1]
    dy[1] = -p[0] * p[0] * y[0]
    _observe(y, o)


@njit(cache=True)
def no_events(y, mode, p, o, g):
    g[0] = 1.0


@njit(cache=True)
def no_rates(y, mode, p, gd):
    gd[:] = 0.0


@njit(cache=True)
def no_scales(p, scale):
    scale[:] = 0.0


@njit(cache=True)
def no_apply(ev, t, y, mode, p, dy, o, work, stick_velocity, stats):
    pass


@njit(cache=True)
def no_turn(ev, t, y, mode, p, dy, o, work, stick_velocity):
    return False


@njit(cache=True)
def no_settle(t, y, mode, p, dy, o, work):
    pass


OSCILLATOR = ModelTag("test_oscillator")
bind(OSCILLATOR, WIRING, rhs=oscillator_rhs, events=no_events, event_rates=no_rates,
     event_scales=no_scales, apply_event=no_apply, turn_slip=no_turn, settle=no_settle)


@njit(cache=True)
def ball_rhs(t, y, mode, p, dy, o, work):
    """Free flight z'' = −g with g = p[0]."""
    dy[0] = y[1]
    dy[1] = -p[0]
    _observe(y, o)


@njit(cache=True)
def ball_events(y, mode, p, o, g):
    g[0] = y[0]  # the height: an impact where it reaches the floor from above


@njit(cache=True)
def ball_bounce(ev, t, y, mode, p, dy, o, work, stick_velocity, stats):
    """The impact: the velocity reverses, times the restitution coefficient p[1]."""
    y[1] = -p[1] * y[1]
    k = int(stats[ST_BOUNCES])
    if k < N_BOUNCE_TIMES:
        stats[ST_BOUNCES + 1 + k] = t
    stats[ST_BOUNCES] += 1.0


BALL = ModelTag("test_bouncing_ball")
bind(BALL, WIRING, rhs=ball_rhs, events=ball_events, event_rates=no_rates, event_scales=no_scales,
     apply_event=ball_bounce, turn_slip=no_turn, settle=no_settle)


def bounce_times(z0: float, g: float, e: float, n: int) -> np.ndarray:
    """The exact impact times of a ball dropped from rest at height z0."""
    t = [np.sqrt(2.0 * z0 / g)]
    v = e * g * t[0]
    for _ in range(n - 1):
        t.append(t[-1] + 2.0 * v / g)
        v *= e
    return np.array(t)
