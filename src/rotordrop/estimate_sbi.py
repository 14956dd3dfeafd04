"""c_Tf from a record by simulation (docs/estimate.md, "The simulation route"): the route for a
record the direct one cannot read, a drop in backward whirl above all.

Every record has a few summary statistics, computed the same way from it and from simulated
records of the machine (``record_statistics``): over the record's later part, the share of
the time in backward whirl, the median whirl speed over the spin, the spin's relative decay
rate and the median eccentricity over the clearance. The machine's case is simulated on a
grid of c_Tf (``GRID``), at each point a small Monte Carlo of touchdowns (the unbalances'
phases and the initial offset perturbed), each run recorded at the record's rate. At each
pair of neighbouring points the record is consistent when their drops of its own regime
(backward or forward whirl) span each of its statistics, within their range plus a floor: the
interval is the span of the consistent pairs, so it is as wide as the chaotic spread of the
outcomes makes it, and places a record between two points where the outcome changes fast (a
backward rub turning into dry whip). The estimate is the point inside it of the largest
Gaussian synthetic likelihood (Wood 2010, Nature 466:1102-1104; diagonal, each spread
floored).

Above the machine's backward threshold the statistics barely change with c_Tf (the whirl is
the rub's), so a backward record's interval is bounded below and runs to the grid's end: the
output says so (``open_above``).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .config import Config, stations
from .record import Record

GRID = tuple(0.02 * 1.5 ** k for k in range(16))  # 0.02 … 8.8
N_DROPS = 8  # per grid point
STATS_FROM_S = 0.3  # the statistics' window starts here (after the first impacts)
STAT_NAMES = ("backward_share", "whirl_ratio", "spin_decay_per_s", "eccentricity_ratio")
# Each statistic's floor: the least spread of a grid point's drops, and the tolerance of a
# record's statistic against their range (the sensors' noise and a drop's own variation)
SPREAD_FLOOR = (0.05, 0.05, 1e-4, 0.03)
PHASE = "uniform:0:6.283185307179586"  # an unbalance's phase, unknown at a drop
OFFSET_SPREAD_M = 2e-05  # the spread of the journal's offset at the drop (each axis)


def record_statistics(record: Record, cfg: Config) -> np.ndarray:
    """The record's summary statistics (``STAT_NAMES``) over its time from ``STATS_FROM_S``,
    every station's together: the share of samples whirling backward (whirl speed below
    −0.1 Ω), the median whirl speed over the spin (clipped to ±20), the spin's decay rate
    relative to its start (1/s), the median eccentricity over the clearance."""
    from .estimate import whirl_speed

    if missing := [st.name for st in stations(cfg) if st.name not in record.planes]:
        raise ValueError(f"the record has no plane at station {', '.join(missing)} (map it "
                         "there first: rotordrop.record.station_planes)")
    t = record.time_s
    m = t >= t[0] + STATS_FROM_S
    if m.sum() < 10:
        raise ValueError(f"the record is too short for the simulation route (it needs more "
                         f"than {STATS_FROM_S} s)")
    om = record.spin_speed_rad_s
    back, ratio, ecc = [], [], []
    for st in stations(cfg):
        w = whirl_speed(record, st.name)[m] / om[m]
        ok = np.isfinite(w)
        back.append(np.mean(w[ok] < -0.1))
        ratio.append(np.median(np.clip(w[ok], -20.0, 20.0)))
        x, y = record.planes[st.name]
        ecc.append(np.median(np.hypot(x[m], y[m])) / st.clearance_m)
    tm = t[m]
    decay = -np.polyfit(tm - tm[0], om[m], 1)[0] / om[0]
    return np.array([np.mean(back), np.mean(ratio), decay, np.mean(ecc)])


def simulation_estimate(record: Record, cfg: Config, *, grid=GRID, n_drops: int = N_DROPS,
                        seed: int = 0) -> dict[str, Any]:
    """c_Tf by the simulation route: {estimate, low, high, method, open_above, open_below, …}.
    The record starts at the drop (its first sample the touchdown's start, as the case's
    initial state); the simulations start at its first spin speed, as long as it and
    recorded at its rate with its noise."""
    from .api import simulate
    from .reconstruct import _noise
    from .record import station_planes, synth_record

    if n_drops < 2 or len(grid) < 2:
        raise ValueError(f"n_drops = {n_drops}, {len(grid)} grid points: the route needs at "
                         "least 2 of each (a spread, a pair)")
    if cfg.model not in ("rigid_3dof", "rigid_5dof"):
        raise ValueError(f"machine.model = {cfg.model!r}: the simulation route perturbs a rigid "
                         "rotor's unbalance phases (rigid_3dof, rigid_5dof)")
    record = station_planes(record, cfg)
    s_rec = record_statistics(record, cfg)
    keys = [f"machine.stations.{st.name}.bearing.friction_torque_coefficient"
            for st in stations(cfg)]
    duration = float(record.time_s[-1] - record.time_s[0])
    rate = record.rate_hz
    noise = _noise(record)
    # its spin at the drop: the first 10 ms's median (a tachometer's noise left out)
    spin0 = float(np.median(record.spin_speed_rad_s[record.time_s <= record.time_s[0] + 0.01]))
    base = cfg.with_overrides({"stop.t_end_s": duration, "stop.stop_on_backward_whirl": False,
                               "output.rate_hz": max(rate, cfg.output.rate_hz),
                               "initial_state.spin_speed_rad_s": spin0})
    # The same perturbed touchdowns at every point (common random numbers), around the case's
    # own start.
    samples = perturbed_touchdowns(cfg, n_drops, seed)
    loglik = []
    spreads = []
    for ctf in grid:
        stats = []
        for over in samples:
            sim = simulate(base.with_overrides({**over, **{k: ctf for k in keys}}))
            stats.append(record_statistics(synth_record(sim, rate, noise, seed=seed), cfg))
        S = np.array(stats)
        mu = S.mean(axis=0)
        sd = np.maximum(S.std(axis=0, ddof=1), SPREAD_FLOOR)
        spreads.append(S)
        z = (s_rec - mu) / sd
        loglik.append(float(-0.5 * np.sum(z * z) - np.sum(np.log(sd))))
    ll = np.array(loglik)
    post = np.exp(ll - ll.max())
    post /= post.sum()
    # The interval: every pair of neighbouring grid points whose drops of the record's own
    # regime (backward or forward) span its statistics, each within their range (plus its
    # floor): between two points the outcomes change, often fast (a backward rub turning into
    # dry whip), so the record is placed between them rather than at one.
    back = s_rec[0] > 0.5
    ok = np.array([_spanned(s_rec, np.vstack([spreads[i], spreads[i + 1]]), back)
                   for i in range(len(grid) - 1)])
    matched = bool(ok.any())
    if not matched:
        # No pair's drops span the record's statistics (a rare outcome the 8 drops missed):
        # the span of the points with a drop of the record's regime, said so.
        ok = np.array([np.any((np.vstack([spreads[i], spreads[i + 1]])[:, 0] > 0.5) == back)
                       for i in range(len(grid) - 1)])
    if not ok.any():
        raise ValueError("no c_Tf on the grid gives drops like the record (its statistics "
                         f"{dict(zip(STAT_NAMES, np.round(s_rec, 4).tolist(), strict=True))}):"
                         " the machine's case does not describe it")
    idx = np.flatnonzero(ok)
    lo_i, hi_i = int(idx[0]), int(idx[-1]) + 1
    inside = np.arange(lo_i, hi_i + 1)
    best = int(inside[np.argmax(ll[inside])])
    lo, hi = float(grid[lo_i]), float(grid[hi_i])
    return {"estimate": float(grid[best]), "low": lo, "high": hi,
            "method": "simulation (summary statistics against simulated drops)" + (
                "" if matched else ", no drop matched its statistics: the span of its regime"),
            "matched": matched,
            "open_above": bool(ok[-1]), "open_below": bool(ok[0]),
            "grid": list(map(float, grid)), "consistent_pairs": ok.tolist(),
            "synthetic_log_likelihood": ll.tolist(),
            "record_statistics": dict(zip(STAT_NAMES, s_rec.tolist(), strict=True)),
            "drop_statistics": [S.tolist() for S in spreads], "drops_per_point": n_drops}


def perturbed_touchdowns(cfg: Config, n_drops: int, seed: int = 0) -> list[dict[str, Any]]:
    """``n_drops`` touchdowns around the case's own start, as overrides of it: the offset at the
    drop perturbed by 20 µm (normal, each axis; a rotor with its centre held tilts by that at
    its first station) and the unbalances' phases (a rigid rotor's; a free rotor's static and
    couple ones) drawn uniformly, as a drop's are unknown."""
    from .sweep.spec import SweepSpec, expand

    s0 = cfg.initial_state
    rotor = cfg.machine.rotor
    if cfg.model == "rigid_5dof" and rotor.center_of_mass_fixed:
        # its centre is held: the offset at the first station is a tilt about it
        # (x = h ψ_y, y = −h ψ_x)
        h = abs(stations(cfg)[0].height_m)
        perturb = {"initial_state.tilt_y_rad": f"normal:{s0.tilt_y_rad}:{OFFSET_SPREAD_M / h}",
                   "initial_state.tilt_x_rad": f"normal:{s0.tilt_x_rad}:{OFFSET_SPREAD_M / h}"}
    else:
        perturb = {"initial_state.x_m": f"normal:{s0.x_m}:{OFFSET_SPREAD_M}",
                   "initial_state.y_m": f"normal:{s0.y_m}:{OFFSET_SPREAD_M}"}
    phases = {"rigid_3dof": ("machine.rotor.unbalance_phase_rad",),
              "rigid_5dof": ("machine.rotor.static_unbalance_phase_rad",
                             "machine.rotor.couple_unbalance_phase_rad")}.get(cfg.model, ())
    for key in phases:
        perturb[key] = PHASE
    draws = SweepSpec(random=perturb, n_samples=n_drops, seed=seed)
    return [c.overrides for c in expand(cfg, draws)]


def _spanned(s_rec: np.ndarray, S: np.ndarray, backward: bool) -> bool:
    """True when the drops ``S`` of the record's regime (backward share above ½ or not) span
    each of its statistics, within their range widened by the statistic's floor."""
    same = S[(S[:, 0] > 0.5) == backward]
    if same.size == 0:
        return False
    floor = np.asarray(SPREAD_FLOOR)
    return bool(np.all((s_rec >= same.min(axis=0) - floor) & (s_rec <= same.max(axis=0) + floor)))
