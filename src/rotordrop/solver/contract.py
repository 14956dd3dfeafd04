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

``work`` is the model's scratch space (``ModelSpec.n_work`` entries): it lives as long as the
run, but what it holds between two calls is not the model's to rely on.

The wiring (:class:`Wiring`) says which observables the integrator reads: the step cap's
contact period, the contact flags, the force the force stop watches, the validity flags, the
peak-hold channels and the contact-log channels.
"""

from __future__ import annotations

import hashlib
import inspect
from pathlib import Path
from typing import NamedTuple

import numpy as np
from numba import types
from numba.core.typing import signature
from numba.extending import (
    NativeValue,
    intrinsic,
    models,
    overload,
    register_model,
    typeof_impl,
    unbox,
)


class ModelType(types.Type):
    """The Numba type of one model: the integrator is specialised (and cached) per model.

    Its name carries a digest of the model's code and wiring (see :func:`bind`): Numba's cache
    of the integrator is keyed by its argument types and checked only against the integrator's
    own source file, so without the digest an edited model would run its old compiled code."""

    def __init__(self, model_name: str, digest: str) -> None:
        self.model_name = model_name
        self.digest = digest
        super().__init__(name=f"rotordrop.Model({model_name}@{digest})")


register_model(ModelType)(models.OpaqueModel)


@unbox(ModelType)
def _unbox_model(typ, obj, c):
    return NativeValue(c.context.get_dummy_value())


class ModelTag:
    """The value a kernel receives for a model (it carries nothing but its type, set by
    :func:`bind`)."""

    __slots__ = ("name", "numba_type", "wiring")

    def __init__(self, name: str) -> None:
        self.name = name
        self.numba_type: ModelType | None = None  # set by bind()
        self.wiring: Wiring | None = None  # set by bind()

    def __repr__(self) -> str:
        return f"ModelTag({self.name!r})"


@typeof_impl.register(ModelTag)
def _typeof_model(val: ModelTag, c) -> ModelType:
    if val.numba_type is None:
        raise TypeError(f"model {val.name!r} is not bound (rotordrop.solver.contract.bind)")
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
    # [angle state, x₁, y₁, x₂, y₂, …]: the state whose rate the step's rotating coordinates
    # follow, and the pairs of states that are the x and y components of one lateral vector
    # (empty: the model's steps are always taken in the inertial frame)
    frame: np.ndarray


# Slots of Wiring.reads: the smallest mass/stiffness ratio of the contacts (the step cap is a
# fraction of 2π√ of it), "any contact", "a contact whose time is counted", the contact force.
R_PERIOD, R_IN_CONTACT, R_IN_TIMED_CONTACT, R_FORCE = range(4)


def wiring(*, reads, peak_obs, contact_events, channels, validity, frame=None) -> Wiring:
    """A Wiring from plain sequences; ``channels``: (slot, force, secondary, onset stat) per
    contact-log channel; ``validity``: (observable, first-invalid statistic) pairs; ``frame``:
    (angle state, ((x, y), …)), the spin angle and the lateral vectors' state pairs, or None."""

    def arr(values) -> np.ndarray:
        return np.asarray(values, dtype=np.int64).reshape(-1)

    ch = np.asarray(channels, dtype=np.int64).reshape(-1, 4)
    va = np.asarray(validity, dtype=np.int64).reshape(-1, 2)
    fr = np.zeros(0, dtype=np.int64)
    if frame is not None:
        angle, pairs = frame
        pairs = np.asarray(pairs, dtype=np.int64).reshape(-1, 2)
        flat = [int(angle), *pairs.ravel().tolist()]
        if len(set(flat)) != len(flat) or min(flat) < 0:
            raise ValueError(f"wiring: frame {frame!r} must name distinct, non-negative states")
        fr = np.asarray(flat, dtype=np.int64)
    return Wiring(
        arr(reads), arr(peak_obs), arr(contact_events), ch[:, 0].copy(), ch[:, 1].copy(),
        ch[:, 2].copy(), ch[:, 3].copy(), va[:, 0].copy(), va[:, 1].copy(), fr,
    )


# Each contract function is an intrinsic that emits a direct call of the bound model's own
# compiled function: no wrapper in between, which would cost a call with seven array
# arguments (~60 ns) on every right-hand-side evaluation.
_BOUND: dict[tuple[str, ModelType], object] = {}
# Bound functions that take the model as their first argument (see ``takes_model``).
_TAKES_MODEL: set[object] = set()


def takes_model(f):
    """Mark a compiled function as one that takes the model as its first argument, so that a
    function shared by several models (``models.common.hybrid``) can call the contract's names
    of whichever model it runs for; the contract passes the model on to it."""
    _TAKES_MODEL.add(f)
    return f


def _forward(name: str, typingctx, model, argtys: tuple):
    """Typing and code of ``name(model, *args)``: a direct call of the function bound to
    ``name`` for ``model`` (given the model too if it takes it)."""
    f = _BOUND.get((name, model))
    if f is None:
        raise TypeError(f"{name}() has no function for {model}: bind the model first")
    with_model = f in _TAKES_MODEL
    fnty = typingctx.resolve_value_type(f)
    sig_f = fnty.get_call_type(typingctx, (model, *argtys) if with_model else argtys, {})
    sig = signature(sig_f.return_type, model, *argtys)

    def codegen(context, builder, sig_, args):
        return context.get_function(fnty, sig_f)(builder, args if with_model else args[1:])

    return sig, codegen


@intrinsic
def rhs(typingctx, model, t, y, mode, p, dy, o, work):
    return _forward("rhs", typingctx, model, (t, y, mode, p, dy, o, work))


@intrinsic
def events(typingctx, model, y, mode, p, o, g):
    return _forward("events", typingctx, model, (y, mode, p, o, g))


@intrinsic
def event_rates(typingctx, model, y, mode, p, gd):
    return _forward("event_rates", typingctx, model, (y, mode, p, gd))


@intrinsic
def event_scales(typingctx, model, p, scale):
    return _forward("event_scales", typingctx, model, (p, scale))


@intrinsic
def apply_event(typingctx, model, ev, t, y, mode, p, dy, o, work, stick_velocity, stats):
    return _forward("apply_event", typingctx, model,
                    (ev, t, y, mode, p, dy, o, work, stick_velocity, stats))


@intrinsic
def turn_slip(typingctx, model, ev, t, y, mode, p, dy, o, work, stick_velocity):
    return _forward("turn_slip", typingctx, model, (ev, t, y, mode, p, dy, o, work, stick_velocity))


@intrinsic
def settle(typingctx, model, t, y, mode, p, dy, o, work):
    return _forward("settle", typingctx, model, (t, y, mode, p, dy, o, work))


def wiring_of(model):
    raise NotImplementedError("wiring_of() runs in compiled code only")


CONTRACT = ("rhs", "events", "event_rates", "event_scales", "apply_event", "turn_slip", "settle")


# The shared code every model's kernel is made of (the solver's own files, which Numba's cache
# of the integrator does not follow beyond integrator.py, and the shared physics): an edit
# there recompiles every model's kernel.
_SHARED = ("solver", "models/common", "bearing")
_ROOT = Path(__file__).resolve().parents[1]
# name → (digest, type) of the models bound in this process.
_NAMES: dict[str, tuple[str, ModelType]] = {}


def code_digest(functions: dict, wiring: Wiring, depends_on: tuple = ()) -> str:
    """A digest of what a model's compiled kernel is made of: the source files of its bound
    functions, of the solver and the shared physics (``solver``, ``models/common``,
    ``bearing``) and of ``depends_on``
    (other files its functions call into), which function plays which part, and its wiring."""
    h = hashlib.sha256()
    files = {Path(inspect.getsourcefile(getattr(f, "py_func", f))).resolve()
             for f in functions.values()}
    for folder in _SHARED:
        files.update((_ROOT / folder).glob("*.py"))
    files.update(Path(f).resolve() for f in depends_on)
    for path in sorted(files):
        h.update(str(path.relative_to(_ROOT) if path.is_relative_to(_ROOT) else path.name)
                 .encode())
        h.update(path.read_bytes())
    for role in sorted(functions):  # which function plays which part
        f = getattr(functions[role], "py_func", functions[role])
        h.update(f"{role}={f.__module__}.{f.__qualname__};".encode())
    for a in wiring:
        h.update(np.ascontiguousarray(a, dtype=np.int64).tobytes())
        h.update(b"|")
    return h.hexdigest()[:16]


def bind(tag: ModelTag, wiring: Wiring, *, depends_on: tuple = (), hooks: dict | None = None,
         **functions) -> None:
    """Make the contract's names mean ``functions`` (compiled, the contract's arguments less
    ``model``, unless marked with :func:`takes_model`) for the model ``tag`` in compiled code,
    and ``wiring_of(model)`` its wiring. Every name of ``CONTRACT`` is needed; ``hooks`` binds
    further names the same way, for code a family of models shares (whose intrinsics call
    :func:`_forward` with the hook's name: ``models.common.hybrid``).

    The wiring's arrays become constants of the compiled integrator (Numba freezes the arrays a
    compiled function closes over), so its loops over channels have fixed trip counts. The
    model's type carries :func:`code_digest`, so an edited model is compiled anew rather than
    served from the cache; ``depends_on`` names further source files its functions call into.
    A name is bound once per process: binding it again with other code is refused (restart the
    interpreter), with the same code it is the same model."""
    missing = set(CONTRACT) - set(functions)
    extra = set(functions) - set(CONTRACT)
    if missing or extra:
        raise TypeError(f"bind({tag.name!r}): missing {sorted(missing)}, unknown {sorted(extra)}")
    if tag.wiring is not None:
        raise TypeError(f"bind({tag.name!r}): the model is bound already")
    clash = set(hooks or {}) & set(CONTRACT)
    if clash:
        raise TypeError(f"bind({tag.name!r}): hooks {sorted(clash)} are contract names")
    functions = {**functions, **(hooks or {})}
    digest = code_digest(functions, wiring, depends_on)
    known = _NAMES.get(tag.name)
    if known is not None and known[0] != digest:
        raise TypeError(f"bind({tag.name!r}): a model of this name is bound already with other "
                        "code or wiring in this process; restart the interpreter to use the new one")
    tag.wiring = wiring
    if known is not None:
        tag.numba_type = known[1]
        for name, f in functions.items():
            _BOUND[(name, known[1])] = f
        return
    T = ModelType(tag.name, digest)
    tag.numba_type = T
    _NAMES[tag.name] = (digest, T)
    for name, f in functions.items():
        _BOUND[(name, T)] = f
    w_arrays = tuple(np.ascontiguousarray(a, dtype=np.int64) for a in wiring)
    (w_reads, w_peak, w_contact, w_slot, w_force, w_secondary, w_onset, w_valid,
     w_valid_stat, w_frame) = w_arrays

    @overload(wiring_of, inline="always")
    def _wiring(model):
        if model == T:
            return lambda model: Wiring(w_reads, w_peak, w_contact, w_slot, w_force, w_secondary,
                                        w_onset, w_valid, w_valid_stat, w_frame)
