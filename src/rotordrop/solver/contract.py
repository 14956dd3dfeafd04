"""What the generic integrator asks of a model: seven compiled functions and a wiring record.

A model is a value of its own Numba type (``ModelTag``), so the integrator is compiled once per
model, statically dispatched, with Numba's on-disk cache: a kernel taking functions as
arguments would be compiled again in every process. A model binds its functions to the names
below with :func:`bind`; inside compiled code ``rhs(model, …)`` is then the model's own.

The functions (all arrays flat float64, ``mode`` int64; each fills its outputs in place):

``rhs(model, t, y, mode, p, dy, o, work)``
    state derivative ``dy`` and observables ``o`` at (t, y) in ``mode``;
``events(model, y, mode, p, o, g)``
    event functions ``g`` (a mode changes where one crosses zero from above);
``event_rates(model, y, mode, p, gd)``
    time derivatives of the contact event functions (0 for the others);
``event_scales(model, p, scale)``
    the length each contact event is measured against; 0 marks a non-contact event;
``apply_event(model, ev, t, y, mode, p, dy, o, work, stick_velocity, stats)``
    change the mode for event ``ev`` at (t, y) (and count what the model counts in ``stats``);
``turn_slip(model, ev, t, y, mode, p, dy, o, work, stick_velocity) -> bool``
    turn a friction interface slipping against its assumed direction (False: nothing to do);
``settle(model, t, y, mode, p, dy, o, work)``
    make the modes consistent at (t, y) (used once at the start).

The wiring (:class:`Wiring`) says which observables the integrator reads: the step cap's
contact period, the contact flags, the force the force stop watches, the validity flags, the
peak-hold channels and the contact-log channels.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import types
from numba.extending import NativeValue, models, overload, register_model, typeof_impl, unbox


class ModelType(types.Type):
    """The Numba type of one model: the integrator is specialised (and cached) per model."""

    def __init__(self, model_name: str) -> None:
        self.model_name = model_name
        super().__init__(name=f"rotordrop.Model({model_name})")


register_model(ModelType)(models.OpaqueModel)


@unbox(ModelType)
def _unbox_model(typ, obj, c):
    return NativeValue(c.context.get_dummy_value())


class ModelTag:
    """The value a kernel receives for a model (it carries nothing but its type)."""

    __slots__ = ("name", "numba_type")

    def __init__(self, name: str) -> None:
        self.name = name
        self.numba_type = ModelType(name)

    def __repr__(self) -> str:
        return f"ModelTag({self.name!r})"


@typeof_impl.register(ModelTag)
def _typeof_model(val: ModelTag, c) -> ModelType:
    return val.numba_type


class Wiring(NamedTuple):
    """Indices (int64 arrays) of what the integrator reads from a model's observables and
    writes into its statistics; see the module text. ``reads`` holds, at ``R_*``:"""

    reads: np.ndarray  # R_PERIOD, R_IN_CONTACT, R_IN_TIMED_CONTACT, R_FORCE (obs indices)
    peak_obs: np.ndarray  # observables with peak-hold channels
    contact_events: np.ndarray  # events whose function is a signed penetration
    channel_slot: np.ndarray  # per contact-log channel: its contact flag's mode slot (-1 none)
    channel_force: np.ndarray  # … the observable of its contact force
    channel_secondary: np.ndarray  # … a second observable whose maximum it logs (ball load)
    channel_onset_stat: np.ndarray  # … the statistic counting its onsets
    valid_obs: np.ndarray  # observables that are 1 while a model is in its range of validity
    valid_stat: np.ndarray  # … and the statistic holding the first time each was not


# Slots of Wiring.reads: the smallest mass/stiffness ratio of the contacts (the step cap is a
# fraction of 2π√ of it), "any contact", "a contact whose time is counted", the contact force.
R_PERIOD, R_IN_CONTACT, R_IN_TIMED_CONTACT, R_FORCE = range(4)


def wiring(*, reads, peak_obs, contact_events, channels, validity) -> Wiring:
    """A Wiring from plain sequences; ``channels``: (slot, force, secondary, onset stat) per
    contact-log channel; ``validity``: (observable, first-invalid statistic) pairs."""

    def arr(values) -> np.ndarray:
        return np.asarray(values, dtype=np.int64).reshape(-1)

    ch = np.asarray(channels, dtype=np.int64).reshape(-1, 4)
    va = np.asarray(validity, dtype=np.int64).reshape(-1, 2)
    return Wiring(
        arr(reads),
        arr(peak_obs),
        arr(contact_events),
        ch[:, 0].copy(),
        ch[:, 1].copy(),
        ch[:, 2].copy(),
        ch[:, 3].copy(),
        va[:, 0].copy(),
        va[:, 1].copy(),
    )


def rhs(model, t, y, mode, p, dy, o, work):
    raise NotImplementedError("rhs() runs in compiled code only")


def events(model, y, mode, p, o, g):
    raise NotImplementedError("events() runs in compiled code only")


def event_rates(model, y, mode, p, gd):
    raise NotImplementedError("event_rates() runs in compiled code only")


def event_scales(model, p, scale):
    raise NotImplementedError("event_scales() runs in compiled code only")


def apply_event(model, ev, t, y, mode, p, dy, o, work, stick_velocity, stats):
    raise NotImplementedError("apply_event() runs in compiled code only")


def turn_slip(model, ev, t, y, mode, p, dy, o, work, stick_velocity):
    raise NotImplementedError("turn_slip() runs in compiled code only")


def settle(model, t, y, mode, p, dy, o, work):
    raise NotImplementedError("settle() runs in compiled code only")


CONTRACT = ("rhs", "events", "event_rates", "event_scales", "apply_event", "turn_slip", "settle")


def bind(tag: ModelTag, **functions) -> None:
    """Make the contract's names mean ``functions`` (compiled, the contract's arguments less
    ``model``) for the model ``tag`` in compiled code. Every name of ``CONTRACT`` is needed."""
    missing = set(CONTRACT) - set(functions)
    extra = set(functions) - set(CONTRACT)
    if missing or extra:
        raise TypeError(f"bind({tag.name!r}): missing {sorted(missing)}, unknown {sorted(extra)}")
    T = tag.numba_type
    f_rhs = functions["rhs"]
    f_events = functions["events"]
    f_rates = functions["event_rates"]
    f_scales = functions["event_scales"]
    f_apply = functions["apply_event"]
    f_turn = functions["turn_slip"]
    f_settle = functions["settle"]

    @overload(rhs)
    def _rhs(model, t, y, mode, p, dy, o, work):
        if model == T:
            return lambda model, t, y, mode, p, dy, o, work: f_rhs(t, y, mode, p, dy, o, work)

    @overload(events)
    def _events(model, y, mode, p, o, g):
        if model == T:
            return lambda model, y, mode, p, o, g: f_events(y, mode, p, o, g)

    @overload(event_rates)
    def _rates(model, y, mode, p, gd):
        if model == T:
            return lambda model, y, mode, p, gd: f_rates(y, mode, p, gd)

    @overload(event_scales)
    def _scales(model, p, scale):
        if model == T:
            return lambda model, p, scale: f_scales(p, scale)

    @overload(apply_event)
    def _apply(model, ev, t, y, mode, p, dy, o, work, stick_velocity, stats):
        if model == T:
            return lambda model, ev, t, y, mode, p, dy, o, work, stick_velocity, stats: f_apply(
                ev, t, y, mode, p, dy, o, work, stick_velocity, stats
            )

    @overload(turn_slip)
    def _turn(model, ev, t, y, mode, p, dy, o, work, stick_velocity):
        if model == T:
            return lambda model, ev, t, y, mode, p, dy, o, work, stick_velocity: f_turn(
                ev, t, y, mode, p, dy, o, work, stick_velocity
            )

    @overload(settle)
    def _settle(model, t, y, mode, p, dy, o, work):
        if model == T:
            return lambda model, t, y, mode, p, dy, o, work: f_settle(t, y, mode, p, dy, o, work)
