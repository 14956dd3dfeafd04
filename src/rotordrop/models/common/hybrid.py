"""The mode logic of the hybrid friction model (model.md §6.2, §8.3), written once for every model
whose friction interfaces switch between stick and slip.

A model describes its interfaces and contacts through two hooks, bound with its contract
functions (``solver.contract.bind(..., hooks={"interface": …, "tables": …})``):

``interface(i, y, mode, p, o) -> (slot, margin, force, velocity, active)``
    interface ``i``'s mode slot, its stick margin (bound minus |stick force|, from the last
    evaluation), its stick force, its slip velocity (kinematic: the same in every mode) and
    whether it carries friction now;
``tables() -> (n_interfaces, axial, event_interface, contacts)``
    how many interfaces it has; which is the axial cylinder friction (it takes the direction
    of the axial motion at a radial contact onset and at the end face's release); per event,
    the interface whose stick/slip event it is; per event, what a contact event switches:
    (flag slot, interface whose friction starts with it, onset statistic, first-time
    statistic, 1 for the end face), a flag slot of −1 for the events that are not contacts
    (``contact_table`` builds it).

The functions here take the model as their first argument (``solver.contract.takes_model``)
and are bound as its ``apply_event``, ``turn_slip`` and ``settle``.
"""

from __future__ import annotations

import numpy as np
from numba.extending import intrinsic

from ..._jit import njit
from ...solver.contract import _forward, rhs, takes_model
from .stick import ZERO_SLIP


@intrinsic
def interface(typingctx, model, i, y, mode, p, o):
    return _forward("interface", typingctx, model, (i, y, mode, p, o))


@intrinsic
def tables(typingctx, model):
    return _forward("tables", typingctx, model, ())


def contact_table(n_event: int, contacts: dict[int, tuple[int, int, int, int, bool]]) -> np.ndarray:
    """The ``contacts`` table of ``tables()``: event → (flag slot, interface, onset statistic,
    first-time statistic, end face); −1 rows for the other events."""
    out = np.full((n_event, 5), -1, dtype=np.int64)
    for ev, (flag, i, n_stat, t_stat, axial) in contacts.items():
        out[ev] = (flag, i, n_stat, t_stat, 1 if axial else 0)
    return out


# A slip velocity opposing the assumed direction by more than this (m/s, rad/s) is turned when
# the modes are settled.
OPPOSING_SLIP = 1e-9


@njit(cache=True, borrowed=True, error_model="numpy")
def _sign(v: float) -> int:
    return 1 if v > 0.0 else (-1 if v < 0.0 else 0)


@njit(cache=True, borrowed=True, error_model="numpy")
def _direction(v: float) -> int:
    """The direction of a motion about to be opposed by friction (+1 when there is none)."""
    return _sign(v) if v != 0.0 else 1


@takes_model
@njit(cache=True, borrowed=True, error_model="numpy")
def try_stick(model, i: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray,
              dy: np.ndarray, o: np.ndarray, work: np.ndarray, velocity: float) -> None:
    """Enter stick on interface ``i`` if its stick force is within the bound; else slip the way
    the stick force could not prevent (``velocity``'s way if there is none)."""
    slot = interface(model, i, y, mode, p, o)[0]
    mode[slot] = 0
    rhs(model, t, y, mode, p, dy, o, work)
    margin, force = interface(model, i, y, mode, p, o)[1:3]
    if margin > 0.0:
        return
    s = -_sign(force)
    if s == 0:
        s = _direction(velocity)
    mode[slot] = s


@njit(cache=True, borrowed=True, error_model="numpy")
def start_friction(model, i: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray,
                   dy: np.ndarray, o: np.ndarray, work: np.ndarray, stick_velocity: float) -> None:
    """A new contact's friction starts in stick if it slides slower than ``stick_velocity``,
    else slipping its way."""
    slot, _, _, vel, _ = interface(model, i, y, mode, p, o)
    if abs(vel) < stick_velocity:
        try_stick(model, i, t, y, mode, p, dy, o, work, vel)
    else:
        mode[slot] = _sign(vel)


@takes_model
@njit(cache=True, borrowed=True, error_model="numpy")
def apply_event(model, ev: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray,
                dy: np.ndarray, o: np.ndarray, work: np.ndarray, stick_velocity: float,
                stats: np.ndarray) -> None:
    """Change the mode for event ``ev`` located at (t, y), counting contact onsets in ``stats``,
    then settle the modes."""
    rhs(model, t, y, mode, p, dy, o, work)
    _, ax, event_iface, contacts = tables(model)
    flag, i, n_stat, t_stat, axial = contacts[ev]
    ax_slot, _, _, vz, _ = interface(model, ax, y, mode, p, o)
    if flag >= 0 and mode[flag] == 1:  # a contact ends
        mode[flag] = 0
        if axial == 1:
            # The axial cylinder friction takes over from the face: slip the way z moves.
            if abs(vz) < stick_velocity and interface(model, ax, y, mode, p, o)[4]:
                try_stick(model, ax, t, y, mode, p, dy, o, work, vz)
            else:
                mode[ax_slot] = _direction(vz)
    elif flag >= 0:  # a contact begins
        mode[flag] = 1
        stats[n_stat] += 1.0
        if stats[t_stat] < 0.0:
            stats[t_stat] = t
        start_friction(model, i, t, y, mode, p, dy, o, work, stick_velocity)
        if axial == 0:
            mode[ax_slot] = _direction(vz)
    else:
        i = event_iface[ev]
        slot, _, _, vel, _ = interface(model, i, y, mode, p, o)
        if mode[slot] != 0:
            # Slip velocity reached zero: stick, or reverse if the bound cannot hold.
            try_stick(model, i, t, y, mode, p, dy, o, work, -mode[slot] * 1.0)
        else:
            # Stick bound exceeded: slip in the direction of the excess force.
            try_stick(model, i, t, y, mode, p, dy, o, work, vel)
    settle_modes(model, t, y, mode, p, dy, o, work)


@takes_model
@njit(cache=True, borrowed=True, error_model="numpy")
def settle_modes(model, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray, dy: np.ndarray,
                 o: np.ndarray, work: np.ndarray) -> None:
    """Make the modes consistent at (t, y) after a switch.

    Turns a slipping interface whose slip velocity clearly opposes its assumed direction (one
    that just became active again), releases every stuck interface whose bound is violated (a
    coupled stick change can do that), and, once a coupled interface has changed, asks an
    interface slipping at (nearly) zero speed again which way the forces take it. At most two
    rounds per interface.
    """
    n = tables(model)[0]
    settled_other = False
    for _ in range(2 * n):
        rhs(model, t, y, mode, p, dy, o, work)
        changed = False
        for i in range(n):
            slot, _, _, vel, _ = interface(model, i, y, mode, p, o)
            if mode[slot] != 0 and mode[slot] * vel < -OPPOSING_SLIP:
                mode[slot] = _sign(vel)
                changed = True
        if changed:
            settled_other = True
            continue
        for i in range(n):
            slot, margin, force, _, active = interface(model, i, y, mode, p, o)
            if active and mode[slot] == 0 and margin < 0.0:
                s = -_sign(force)
                mode[slot] = s if s != 0 else 1
                changed = True
                break
        if changed:
            settled_other = True
            continue
        # Without a coupled change a zero-speed slip's direction stands (no chatter).
        if not settled_other:
            return
        for i in range(n):
            slot, _, _, vel, active = interface(model, i, y, mode, p, o)
            if active and mode[slot] != 0 and abs(vel) < ZERO_SLIP:
                before = mode[slot]
                try_stick(model, i, t, y, mode, p, dy, o, work, vel)
                if mode[slot] != before:
                    changed = True
                    break
        if not changed:
            return


@takes_model
@njit(cache=True, borrowed=True, error_model="numpy")
def turn_slip(model, ev: int, t: float, y: np.ndarray, mode: np.ndarray, p: np.ndarray,
              dy: np.ndarray, o: np.ndarray, work: np.ndarray, stick_velocity: float) -> bool:
    """If the interface of event ``ev`` slips faster than ``stick_velocity`` against its mode's
    direction, turn the mode to the actual direction (and settle the others); False otherwise.

    A slip direction chosen at a release can turn out wrong once coupled interfaces change;
    sticking it there (the ordinary event) would hold a slip of centimetres per second."""
    rhs(model, t, y, mode, p, dy, o, work)
    slot, _, _, vel, _ = interface(model, tables(model)[2][ev], y, mode, p, o)
    if mode[slot] == 0 or mode[slot] * vel >= 0.0 or abs(vel) <= stick_velocity:
        return False
    mode[slot] = _sign(vel)
    settle_modes(model, t, y, mode, p, dy, o, work)
    return True

