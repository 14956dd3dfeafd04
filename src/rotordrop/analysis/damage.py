"""Damage per drop (model.md §9.8): rainflow counting of a load history (ASTM E1049-85) and
the life a drop consumes by Palmgren–Miner against the bearing's rating life (ISO 281,
Lundberg–Palmgren), and from it the number of drops the bearing allows.

The basis, and its limits, are stated in model.md §9.8: ISO 281 is written for steady
operation, so the numbers rank drops and designs against each other; they are not a
certified life.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .._jit import njit

# The rating life: 90 % of bearings survive 10⁶ revolutions at the load C (ISO 281:2007).
RATING_REVOLUTIONS = 1e6
LIFE_EXPONENT = 3.0  # ball bearings: L ∝ (C/P)³ (ISO 281; Lundberg & Palmgren 1947)


@njit(cache=True, error_model="numpy", borrowed=True)
def _count_reversals(points: np.ndarray, dirs: np.ndarray, stack: np.ndarray, n: int,
                     direction: float, cycles: np.ndarray, n_cycles: int) -> tuple[int, float, int]:
    """Push the reversals ``points`` (each with the direction of the run it ends) on the stack
    and count the cycles they close (ASTM E1049-85 §5.4.4): the stack is ``stack[:n]``, the
    running direction ``direction``; cycles go to ``cycles[n_cycles:]`` as (range, mean,
    count). Returns the new (n, direction, n_cycles)."""
    for k in range(points.size):
        if direction != 0.0 and dirs[k] == direction:
            stack[n - 1] = points[k]  # the running reversal moves on
        else:
            stack[n] = points[k]
            n += 1
        direction = dirs[k]
        while n >= 3:
            x = abs(stack[n - 1] - stack[n - 2])
            y = abs(stack[n - 2] - stack[n - 3])
            if x < y:
                break
            cycles[n_cycles, 0] = y
            cycles[n_cycles, 1] = 0.5 * (stack[n - 2] + stack[n - 3])
            if n == 3:  # Y contains the start: a half cycle, the start goes
                cycles[n_cycles, 2] = 0.5
                stack[0] = stack[1]
                stack[1] = stack[2]
                n = 2
            else:
                cycles[n_cycles, 2] = 1.0
                stack[n - 3] = stack[n - 1]
                n -= 2
            n_cycles += 1
    return n, direction, n_cycles


class Rainflow:
    """ASTM E1049-85 §5.4.4 rainflow counting, fed a series piece by piece (its unresolved
    reversals are kept on a stack). ``finish`` gives the counted cycles as rows (range, mean,
    count): count 1 for a full cycle, 0.5 for a half cycle (those that contain the start, and
    the residue's)."""

    def __init__(self) -> None:
        self._stack = np.empty(16)
        self._n = 0
        self._parts: list[np.ndarray] = []
        self._last: float | None = None
        self._dir = 0.0

    @property
    def stack(self) -> list[float]:
        """The unresolved reversals, oldest first."""
        return self._stack[: self._n].tolist()

    def add(self, values: np.ndarray) -> None:
        """Feed the next samples: their reversals are found with numpy (a run's samples are
        many, its reversals few), then counted on the stack (compiled)."""
        v = np.asarray(values, dtype=float)
        if v.size == 0:
            return
        if self._last is None:
            self._last = float(v[0])
            self._stack[0] = float(v[0])
            self._n = 1
        x = np.r_[self._last, v]
        d = np.diff(x)
        keep = d != 0.0
        self._last = float(v[-1])
        if not np.any(keep):
            return
        pts, sgn = x[1:][keep], np.sign(d[keep])
        # the last point of each run of one direction: a reversal (the final one provisional)
        ends = np.r_[sgn[1:] != sgn[:-1], True]
        starts = np.r_[True, sgn[1:] != sgn[:-1]]
        points = np.ascontiguousarray(pts[ends])
        dirs = np.ascontiguousarray(sgn[starts])
        if self._stack.size < self._n + points.size + 1:
            grown = np.empty(2 * (self._n + points.size + 1))
            grown[: self._n] = self._stack[: self._n]
            self._stack = grown
        # each cycle counted takes at least one reversal off the stack
        cycles = np.empty((self._n + points.size, 3))
        self._n, self._dir, k = _count_reversals(points, dirs, self._stack, self._n, self._dir,
                                                 cycles, 0)
        self._parts.append(cycles[:k])

    def finish(self) -> np.ndarray:
        """The cycles so far (rows of range, mean, count), with the residue's ranges as half
        cycles. The count is not changed by it: more samples may follow."""
        s = self._stack[: self._n]
        residue = np.column_stack([np.abs(np.diff(s)), 0.5 * (s[1:] + s[:-1]),
                                   np.full(max(s.size - 1, 0), 0.5)])
        return np.concatenate([*self._parts, residue.reshape(-1, 3)])


def rainflow(values) -> np.ndarray:
    """(range, mean, count) rows of a whole series (``Rainflow`` in one piece)."""
    r = Rainflow()
    r.add(np.asarray(values, dtype=float))
    return r.finish()


def rating_ball_load(bearing, rating_N: float) -> float:
    """Q_C: the most loaded ball's load when the station's bearing (a row or a pair, in rotordrop's
    own load model) carries its rated dynamic load C radially, so that a steady radial load F
    gives (Q/Q_C)³ = (F/C)³: exactly at C, within a few % at other loads (the contact angle
    moves with the load). Stribeck's 5 C/(Z cos α) is this for a row with some clearance; the
    model's own load distribution is used instead, so that the basis and the loads agree."""
    dr, da = bearing.deflections(float(rating_N), 0.0)
    return float(bearing.max_ball_load(dr, da))


def race_point_cycles_per_revolution(row) -> float:
    """Ball passes over a point of the outer race per revolution of the inner ring, Z (1 − γ)/2
    (γ = D cos α / d_m); a roller bearing says its own (``race_point_cycles_per_revolution``)."""
    if hasattr(row, "race_point_cycles_per_revolution"):
        return row.race_point_cycles_per_revolution()
    g = row.ball_diameter_m * math.cos(row.free_contact_angle_rad) / row.pitch_diameter_m
    return row.n_balls * (1.0 - g) / 2.0


def life_exponent(row) -> float:
    """ISO 281's life exponent of the bearing: 3 for ball bearings, 10/3 for roller bearings."""
    return float(getattr(row, "life_exponent", LIFE_EXPONENT))


# The smallest ball-load range counted as an impact cycle, as a fraction of Q_C.
RANGE_GATE = 1e-3


def drop_damage(cycles: np.ndarray | list, rolling_revs_weighted: float,
                row, qc: float, contact_peaks=()) -> dict[str, Any]:
    """The share of the rating life a drop consumes (Palmgren–Miner), in two parts:

    * rolling under load: Σ (Q/Q_C)^p × revolutions of the inner ring while loaded, over
      10⁶ revolutions (``rolling_revs_weighted`` is the first sum; p = 3 for balls, 10/3 for
      rollers, ``life_exponent``);
    * the load cycles of the impacts (the rainflow cycles of the largest ball load, each at its
      peak, all on one point of the outer race): Σ n (Q_peak/Q_C)^p over the rating's stress
      cycles at a race point, 10⁶ Z (1 − γ)/2 (``row``: one row of the bearing). The contact
      log's contacts, each a cycle 0 → its peak → 0 (``contact_peaks``), are a floor: an output
      rate too low to resolve the impacts loses their valleys, the log does not. Cycles of a
      range below ``RANGE_GATE`` Q_C are not impacts and are left out.
    """
    p = life_exponent(row)
    c = np.asarray(cycles, dtype=float).reshape(-1, 3)
    # A cycle whose range is below the gate is a ripple on a held load, not a stress cycle of
    # a race point (its over-rolling is the rolling part's): the integrator's tolerance-level
    # ripple on a steady whirl's ball load, ~0.01–0.1 N on 1.5 kN, would otherwise count
    # thousands of cycles at the full load (ASTM E1049-85 lets a count omit small ranges).
    c = c[c[:, 0] >= RANGE_GATE * qc]
    # summed in order, in Python's arithmetic (numpy's pairwise sum and power differ in the
    # last bit)
    impact = sum(n * ((mean + 0.5 * rng) / qc) ** p for rng, mean, n in c.tolist())
    logged = float(sum((q / qc) ** p for q in contact_peaks if q > 0.0))
    impact = max(impact, logged)
    d_impact = impact / (RATING_REVOLUTIONS * race_point_cycles_per_revolution(row))
    d_roll = rolling_revs_weighted / RATING_REVOLUTIONS
    d = d_impact + d_roll
    return {"damage_rolling": d_roll, "damage_impacts": d_impact, "damage_per_drop": d,
            "allowable_drops": (1.0 / d) if d > 0.0 else math.inf,
            "n_load_cycles": float(c[:, 2].sum()),
            "rating_ball_load_N": qc}
