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


# ---- a ball on a linear spring floor: a contact event with a known contact phase ------------
# Parameters: g, stiffness / mass (ω²), the drop height (the contact event's length scale).
ST_ONSETS = N_SOLVER_STAT + 1
SPRING_WIRING = wiring(reads=(O_PERIOD, O_IN, O_TIMED, O_FORCE), peak_obs=(O_FORCE,),
                       contact_events=(0,), channels=((0, O_FORCE, O_FORCE, ST_ONSETS),),
                       validity=((O_VALID, ST_VALID),))


@njit(cache=True)
def spring_rhs(t, y, mode, p, dy, o, work):
    """z'' = −g, plus ω² (−z) per unit mass while in contact (force per unit mass)."""
    f = p[1] * (-y[0]) if mode[0] == 1 else 0.0
    dy[0] = y[1]
    dy[1] = -p[0] + f
    o[O_PERIOD] = 1.0 / p[1] if mode[0] == 1 else 0.0
    o[O_IN] = float(mode[0])
    o[O_TIMED] = float(mode[0])
    o[O_FORCE] = f
    o[O_X] = abs(y[0])
    o[O_VALID] = 1.0


@njit(cache=True)
def spring_events(y, mode, p, o, g):
    g[0] = -y[0] if mode[0] == 1 else y[0]  # ± the penetration, signed by the contact flag


@njit(cache=True)
def spring_rates(y, mode, p, gd):
    gd[0] = -y[1] if mode[0] == 1 else y[1]


@njit(cache=True)
def spring_scales(p, scale):
    scale[0] = p[2]


@njit(cache=True)
def spring_contact(ev, t, y, mode, p, dy, o, work, stick_velocity, stats):
    mode[0] = 1 - mode[0]
    if mode[0] == 1:
        stats[ST_ONSETS] += 1.0


SPRING_BALL = ModelTag("test_spring_ball")
bind(SPRING_BALL, SPRING_WIRING, rhs=spring_rhs, events=spring_events, event_rates=spring_rates,
     event_scales=spring_scales, apply_event=spring_contact, turn_slip=no_turn, settle=no_settle)


def spring_contacts(z0: float, g: float, w2: float, n: int):
    """Onset, end, peak force (per unit mass) and peak time of the first n contacts of a ball
    dropped from rest at z0 on a lossless linear spring floor (ω² = stiffness / mass)."""
    w = np.sqrt(w2)
    v0 = np.sqrt(2.0 * g * z0)  # impact speed; the contact returns it unchanged
    a, b = g / w2, -v0 / w  # in contact z(τ) = −a + a cos ωτ + b sin ωτ
    phi = np.arctan2(b, a)
    duration = (2.0 * np.pi + 2.0 * phi) / w
    t_peak = (np.pi + phi) / w
    f_peak = w2 * (a + np.hypot(a, b))
    first = np.sqrt(2.0 * z0 / g)
    period = duration + 2.0 * v0 / g
    on = first + period * np.arange(n)
    return on, on + duration, np.full(n, f_peak), on + t_peak
