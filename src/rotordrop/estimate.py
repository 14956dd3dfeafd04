"""Auxiliary-bearing health from a recorded touchdown: the friction torque coefficient c_Tf
from the measured spin-down (docs/estimate.md).

The direct route (model.md §7.4, V14): once the rotor rolls round its AB in co-rotating forward
whirl, the journal and the inner ring turn together (β̇ ≈ Ω) and the ring torque alone slows
both, (J_p + Σ J_IR) Ω̇ ≈ −Σ_k T_IE,k = −c_Tf Σ_k T_k(Ω, F_r,k, F_a,k), T_k the stations'
Palmgren torque (§7.1) at the measured speed and loads. So c_Tf follows from the measured
deceleration (a straight-line fit of Ω(t) over the steady window, with its own interval) and the
bearing model's torque. The route is biased a little: the measured spin-down is slower than
the ring torque alone gives (by about 0.0018 rad/s² on the sun2021 case, 0.3–1.5 % of c_Tf;
about 0.002 in c_Tf on sun2021_b). That bias is measured on the machine's own case at the
estimate (the same estimator applied to a simulated record) and taken out, and its whole size
is kept in the interval: a conservative bound on the correction's error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .config import Config, stations
from .record import Record, station_planes

WHIRL_FILTER_S = 0.02  # the whirl speed's moving window (several revolutions at any spin)
CO_ROTATION_TOLERANCE = 0.05  # |α̇/Ω − 1| in steady co-rotating forward whirl
MIN_WINDOW_S = 0.3  # the shortest steady window a deceleration is fitted over
SETTLE_S = 0.2  # left out at the window's start: the transition's end
# Where the bias cannot be measured (no simulation near the estimate whirls forward), the
# interval allows for it: the largest bias measured on the presets (0.002 in c_Tf, sun2021_b)
# and 5 % of the estimate besides.
FALLBACK_BIAS_ABSOLUTE = 0.002
FALLBACK_BIAS_RELATIVE = 0.05


@dataclass
class Estimate:
    """An estimated value with its interval (95 %), how it was found, and the numbers behind
    it."""

    key: str
    estimate: float
    low: float
    high: float
    method: str
    details: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        return {"estimate": self.estimate, "low": self.low, "high": self.high,
                "method": self.method, **self.details}


def whirl_speed(record: Record, station: str) -> np.ndarray:
    """The journal's whirl speed at a station (rad/s): the unwrapped orbit angle's slope over a
    centred ``WHIRL_FILTER_S`` window."""
    x, y = record.planes[station]
    a = np.unwrap(np.arctan2(y, x))
    t = record.time_s
    n = max(round(WHIRL_FILTER_S * record.rate_hz / 2), 1)
    out = np.full(t.size, np.nan)
    out[n:-n] = (a[2 * n:] - a[: -2 * n]) / (t[2 * n:] - t[: -2 * n])
    return out


def steady_forward_window(record: Record, cfg: Config) -> tuple[int, int]:
    """The longest stretch of samples in which every station's journal rolls round its AB in
    co-rotating forward whirl (whirl speed within ``CO_ROTATION_TOLERANCE`` of the spin, at an
    eccentricity beyond half the clearance, and its inner ring's speed too where the record
    measures it), less its first ``SETTLE_S``; ValueError if none lasts ``MIN_WINDOW_S``."""
    ok = np.ones(record.time_s.size, dtype=bool)
    for st in stations(cfg):
        if st.name not in record.planes:
            raise ValueError(f"the record has no sensor plane at station {st.name!r} (it has "
                             f"{', '.join(record.planes)})")
        w = whirl_speed(record, st.name)
        x, y = record.planes[st.name]
        with np.errstate(invalid="ignore", divide="ignore"):
            ok &= (np.abs(w / record.spin_speed_rad_s - 1.0) < CO_ROTATION_TOLERANCE) & (
                np.hypot(x, y) > 0.5 * st.clearance_m)
            if st.name in record.ring_speed_rad_s:  # a measured ring must turn with the spin
                ring = record.ring_speed_rad_s[st.name] / record.spin_speed_rad_s
                ok &= np.abs(ring - 1.0) < CO_ROTATION_TOLERANCE
    # the longest run of True
    edges = np.flatnonzero(np.diff(np.r_[0, ok.astype(np.int8), 0]))
    runs = edges.reshape(-1, 2)
    if runs.size == 0:
        raise ValueError("the record has no co-rotating forward whirl: the direct route does "
                         "not apply (a backward whirl's spin-down is the cylinder friction's)")
    i0, i1 = max(runs, key=lambda r: r[1] - r[0])
    i0 = int(np.searchsorted(record.time_s, record.time_s[i0] + SETTLE_S))
    if i1 - i0 < 3 or record.time_s[i1 - 1] - record.time_s[i0] < MIN_WINDOW_S:
        raise ValueError(f"the record's steady forward whirl lasts less than {MIN_WINDOW_S} s "
                         "after its settling: too short to fit its deceleration")
    return int(i0), int(i1)


def _station_loads(record: Record, cfg: Config, st, i0: int, i1: int, spin: float
                   ) -> tuple[float, float]:
    """(F_r, F_a) of a station over the window: the radial load from the journal's mean
    eccentricity (model A: the synchronous whirl's inertia, Eq. V13, which needs no exact
    clearance; model B: the bearing's load at the mean deflection), the axial load the weight
    where the station's end face carries it."""
    x, y = record.planes[st.name]
    r = float(np.mean(np.hypot(x[i0:i1], y[i0:i1])))
    rot = cfg.machine.rotor
    g_axial = -cfg.machine.gravity_vector_m_s2[2]
    fa = rot.mass_kg * g_axial if (st.carries_axial and g_axial > 0.0) else 0.0
    if cfg.model == "rigid_3dof":
        m_e = (rot.transverse_inertia_kg_m2 - rot.polar_inertia_kg_m2) / st.height_m ** 2
        fr = m_e * spin ** 2 * r + rot.unbalance_kg_m * spin ** 2
    else:
        # The bearing's load at the mean radial deflection, with the axial deflection that
        # carries the station's axial load.
        bearing = st.bearing.bearing()
        dr = max(r - st.clearance_m, 0.0)
        da = 0.0
        if fa > 0.0:
            from scipy.optimize import brentq

            hi = 1e-6
            while float(bearing.forces(dr, hi)[1]) < fa and hi < 1e-2:
                hi *= 2.0
            da = brentq(lambda d: float(bearing.forces(dr, d)[1]) - fa, 0.0, hi, xtol=1e-12)
        fr = float(bearing.forces(dr, da)[0])
    return max(fr, 0.0), fa


def direct_friction_torque_coefficient(record: Record, cfg: Config, *, bias: float = 0.0,
                                       bias_uncertainty: float = 0.0) -> Estimate:
    """c_Tf by the direct route (module docstring) without the bias correction's simulation:
    ``bias`` (subtracted) and ``bias_uncertainty`` (added to the interval) come from
    :func:`estimate`."""
    from scipy import stats as st_

    i0, i1 = steady_forward_window(record, cfg)
    t = record.time_s[i0:i1]
    w = record.spin_speed_rad_s[i0:i1]
    fit = st_.linregress(t, w)
    spin = float(np.mean(w))
    sts = stations(cfg)
    inertia = cfg.machine.rotor.polar_inertia_kg_m2 + sum(s.bearing.ring_inertia_kg_m2
                                                          for s in sts)
    torque = 0.0
    loads = {}
    for st in sts:
        fr, fa = _station_loads(record, cfg, st, i0, i1, spin)
        torque += st.bearing.bearing().friction_torque(spin, fr, fa)
        loads[st.name] = (fr, fa)
    raw = -inertia * fit.slope / torque
    # The fit's 95 % interval (t distribution), then the bias measured on the case.
    half_fit = st_.t.ppf(0.975, t.size - 2) * fit.stderr * inertia / torque
    value = raw - bias
    half = math.hypot(half_fit, bias_uncertainty)
    return Estimate("friction_torque_coefficient", value, value - half, value + half,
                    "direct (spin-down in co-rotating forward whirl)", {
                        "raw_estimate": raw, "bias_removed": bias,
                        "window_s": [float(t[0]), float(t[-1])],
                        "deceleration_rad_s2": -float(fit.slope),
                        "deceleration_stderr_rad_s2": float(fit.stderr),
                        "mean_spin_speed_rad_s": spin,
                        "palmgren_torque_N_m": torque, "inertia_kg_m2": inertia,
                        "loads_N": {k: list(v) for k, v in loads.items()}})


def estimate(record: Record, cfg: Config, *, correct_bias: bool = True,
             margin: bool = True, route: str = "auto") -> dict[str, Any]:
    """The estimate of c_Tf from a record of the machine ``cfg`` describes (its rotor, its
    bearings; its c_Tf is not used): ``friction_torque_coefficient`` = {estimate, low, high,
    method, …}. With ``correct_bias`` the route's own bias is measured on a simulation of the
    case at the first estimate, as long as the record (module docstring); with ``margin`` the
    health margin: the c_Tf at which the machine starts to whirl backward, and the estimate's
    distance to it (:func:`backward_onset`).

    ``route``: "direct", "simulation" (``estimate_sbi``: summary statistics against simulated
    drops, for a record the direct route cannot read, a backward whirl above all) or "auto",
    the direct route where the record has its steady forward whirl, else the simulation's."""
    if route not in ("auto", "direct", "simulation"):
        raise ValueError(f"route = {route!r}: allowed 'auto', 'direct', 'simulation'")
    bushings = [st.name for st in stations(cfg) if st.bearing.kind == "bushing"]
    if bushings:
        raise ValueError(f"stations {', '.join(bushings)}: a bushing has no ring, so no c_Tf to "
                         "estimate (the estimate needs every station a rolling bearing)")
    names = {st.name for st in stations(cfg)}
    for what, chans in (("inner-ring speed", record.ring_speed_rad_s),
                        ("housing acceleration", record.housing_acceleration_m_s2)):
        if bad := sorted(set(chans) - names):
            raise ValueError(f"record {what} at {', '.join(bad)}: no such station (the "
                             f"stations: {', '.join(sorted(names))})")
    record = station_planes(record, cfg)  # sensors away from the stations: mapped to them
    why_not_direct = ""
    if route == "auto":
        try:
            steady_forward_window(record, cfg)
        except ValueError as exc:
            why_not_direct = str(exc)
    if route == "simulation" or why_not_direct:
        return _simulation_route(record, cfg, margin, why_not_direct)
    first = direct_friction_torque_coefficient(record, cfg)
    bias = 0.0
    failed = ""
    if correct_bias:
        try:
            bias = _route_bias(record, cfg, first.estimate)
        except ValueError as exc:
            failed = str(exc)
    final = direct_friction_torque_coefficient(record, cfg, bias=bias,
                                               bias_uncertainty=abs(bias))
    if failed:
        # Said, not hidden: the estimate is the uncorrected one, its interval widened by the
        # fallback allowance for the unmeasured bias.
        allowance = FALLBACK_BIAS_RELATIVE * abs(first.estimate) + FALLBACK_BIAS_ABSOLUTE
        final = direct_friction_torque_coefficient(record, cfg, bias_uncertainty=allowance)
        final.details["bias_check"] = f"failed: {failed}"
        final.details["bias_allowance"] = allowance
        final.method += ", bias not measured"
    out: dict[str, Any] = {
        "friction_torque_coefficient": final.as_dict(),
        "record": {"samples": int(record.time_s.size), "rate_hz": record.rate_hz,
                   "duration_s": float(record.time_s[-1] - record.time_s[0]),
                   "source": record.meta.get("source", "")}}
    if margin:
        # From the grid's base, not from the estimate: in the band of mixed outcomes a machine
        # that whirled forward in this drop may whirl backward in the next, and the margin
        # then says so (negative).
        onset = backward_onset(cfg)
        threshold = onset.threshold
        out["health_margin"] = {
            **onset.as_dict(),
            "margin": threshold - final.estimate,
            "margin_low": threshold - final.high,  # the worse end of the estimate's interval
            "threshold_over_estimate": threshold / final.estimate if final.estimate > 0
            else math.inf,
            "record_whirls_backward": False,
            "threshold_inside_interval": bool(final.low <= threshold <= final.high)}
    return out


def _simulation_route(record: Record, cfg: Config, margin: bool, why_not_direct: str
                      ) -> dict[str, Any]:
    """The estimate by ``estimate_sbi``, with the health margin: for a record in backward
    whirl, how far above the machine's backward threshold it lies (a negative margin)."""
    from .estimate_sbi import record_statistics, simulation_estimate

    e = simulation_estimate(record, cfg)
    if why_not_direct:
        e["direct_route"] = f"not applicable: {why_not_direct}"
    out: dict[str, Any] = {
        "friction_torque_coefficient": e,
        "record": {"samples": int(record.time_s.size), "rate_hz": record.rate_hz,
                   "duration_s": float(record.time_s[-1] - record.time_s[0]),
                   "source": record.meta.get("source", "")}}
    if margin:
        backward = record_statistics(record, cfg)[0] > 0.5
        # The route's interval is wide, and the threshold may lie inside it: the search starts
        # at the grid's base, so that it finds the first backward c_Tf whatever the interval.
        onset = backward_onset(cfg)
        threshold = onset.threshold
        m = {**onset.as_dict(), "margin": threshold - e["estimate"],
             "threshold_over_estimate": threshold / e["estimate"],
             "record_whirls_backward": bool(backward),
             "threshold_inside_interval": bool(e["low"] <= threshold <= e["high"])}
        if not e["open_above"]:  # an open interval's upper end is the grid's, no bound
            m["margin_low"] = threshold - e["high"]
        out["health_margin"] = m
    return out


# The c_Tf grid a threshold search walks (relative steps): fine enough to place the onset
# within a few per cent, coarse enough for seconds of simulation. It walks in strides of
# THRESHOLD_STRIDE grid steps, then back over the last stride one step at a time.
THRESHOLD_STEP = 1.08
THRESHOLD_STRIDE = 5
THRESHOLD_BASE = 0.01
THRESHOLD_MAX = 10.0
THRESHOLD_DROPS = 8  # touchdowns per c_Tf: the case's own start and perturbed ones


@dataclass
class Onset:
    """Where the machine starts to whirl backward: the smallest grid c_Tf at which one of the
    touchdowns does (inf if none up to ``THRESHOLD_MAX``), the share of them that do there,
    and the largest grid c_Tf below it where none did."""

    threshold: float
    backward_share: float
    last_all_forward: float
    drops: int

    @property
    def open_below(self) -> bool:
        """True when the search's first point already whirls backward: the onset lies there
        or below, unplaced."""
        return not math.isfinite(self.last_all_forward) and math.isfinite(self.threshold)

    def as_dict(self) -> dict[str, Any]:
        return {"backward_threshold": self.threshold,
                "backward_share_at_threshold": self.backward_share,
                "last_all_forward": self.last_all_forward, "threshold_drops": self.drops,
                "threshold_open_below": self.open_below}


def backward_onset(cfg: Config, start: float = THRESHOLD_BASE, *,
                   n_drops: int = THRESHOLD_DROPS, seed: int = 0) -> Onset:
    """The c_Tf at which the machine's case starts to whirl backward, by the paper's rule at
    its check time (the runs stop there): the first point of the grid ``THRESHOLD_BASE`` ×
    ``THRESHOLD_STEP``^k at or above ``start`` at which any of ``n_drops`` touchdowns (the
    case's own start and ``n_drops`` − 1 perturbed as the simulation route's are,
    ``estimate_sbi.perturbed_touchdowns``) whirls backward, found by walking the grid in
    strides of ``THRESHOLD_STRIDE`` points and then back over the last stride point by point
    (a backward point inside an earlier stride, flanked by forward ones, is not seen).

    Between forward and backward lies a band of mixed outcomes (model.md §7.4), where a drop's
    outcome turns on its touchdown state: a machine whose c_Tf lies in it may whirl forward in
    one drop and backward in the next. The onset is the band's lower end, the margin's
    conservative end, as resolved by the drops: a point where fewer than one drop in
    ``n_drops`` whirls backward may pass for forward, and a record may whirl backward below
    it (docs/estimate.md measures how often)."""
    if n_drops < 1:
        raise ValueError(f"n_drops = {n_drops}: at least 1 (the case's own start)")
    # A machine's onset is its case's: kept for the process, so that estimates of several
    # records of one machine search it once (keyed by the whole case, every setting).
    key = (cfg.model_dump_json(), _grid_index(start), n_drops, seed)
    if key not in _ONSETS:
        if len(_ONSETS) >= 32:
            _ONSETS.pop(next(iter(_ONSETS)))
        _ONSETS[key] = _search_onset(cfg, start, n_drops, seed)
    return _ONSETS[key]


_ONSETS: dict[tuple, Onset] = {}


def _grid_index(start: float) -> int:
    """The first grid point's index at or above ``start`` (the grid anchored at
    THRESHOLD_BASE, so that the answer for a machine is the same whatever it starts from)."""
    return max(math.ceil(math.log(start / THRESHOLD_BASE) / math.log(THRESHOLD_STEP) - 1e-9), 0)


def _search_onset(cfg: Config, start: float, n_drops: int, seed: int) -> Onset:
    """``backward_onset``'s walk over the grid."""
    from .api import simulate
    from .estimate_sbi import perturbed_touchdowns

    keys = [f"machine.stations.{st.name}.bearing.friction_torque_coefficient"
            for st in stations(cfg)]
    base = cfg.with_overrides({"stop.t_end_s": cfg.stop.whirl_check_time_s,
                               "stop.stop_on_backward_whirl": False})
    starts = [{}, *perturbed_touchdowns(cfg, n_drops - 1, seed)] if n_drops > 1 else [{}]

    seen: dict[int, list[bool]] = {}  # per grid point, the touchdowns run so far: backward?

    def backward(k: int, every: bool = False) -> int:
        """How many touchdowns at grid point k whirl backward (stopping at the first unless
        ``every``; those already run are not run again)."""
        ctf = THRESHOLD_BASE * THRESHOLD_STEP ** k
        got = seen.setdefault(k, [])
        for over in starts[len(got):]:
            if any(got) and not every:
                break
            res = simulate(base.with_overrides({**over, **{key: ctf for key in keys}}))
            got.append(res.summary.get("whirl_direction") == "backward")
        return sum(got)

    k0 = _grid_index(start)
    k_max = math.floor(math.log(THRESHOLD_MAX / THRESHOLD_BASE) / math.log(THRESHOLD_STEP) + 1e-9)
    k, prev = k0, None
    while k <= k_max and not backward(k):
        prev, k = k, k + THRESHOLD_STRIDE
    if k > k_max:  # the stride stepped over the grid's end: its last points walked one by one
        k = next((j for j in range(k0 if prev is None else prev + 1, k_max + 1) if backward(j)),
                 None)
        if k is None:
            walked = prev is not None or k0 <= k_max
            return Onset(math.inf, 0.0, THRESHOLD_BASE * THRESHOLD_STEP ** k_max if walked
                         else math.nan, n_drops)
    elif prev is not None:  # back over the last stride, one grid step at a time
        k = next((j for j in range(prev + 1, k) if backward(j)), k)
    last = THRESHOLD_BASE * THRESHOLD_STEP ** (k - 1) if k > k0 else math.nan
    return Onset(float(THRESHOLD_BASE * THRESHOLD_STEP ** k), backward(k, every=True) / n_drops,
                 float(last), n_drops)


def _route_bias(record: Record, cfg: Config, ctf: float) -> float:
    """The direct route's bias at c_Tf on the machine's own case: the estimator applied to a
    noiseless simulated record of the case at ``ctf``, less ``ctf``."""

    keys = [f"machine.stations.{st.name}.bearing.friction_torque_coefficient"
            for st in stations(cfg)]
    # As long as the record (its clock need not start at the drop), at least long enough for
    # a steady window.
    duration = max(float(record.time_s[-1] - record.time_s[0]), SETTLE_S + MIN_WINDOW_S + 0.5)
    rate = min(record.rate_hz, cfg.output.rate_hz)
    reasons = []
    # A machine whose outcome flips with c_Tf and the touchdown state (model.md §7.4) may
    # whirl backward at the first estimate from the case's own start: close neighbours, and
    # starts with a lateral velocity, are tried before the check gives up.
    vx0 = cfg.initial_state.vx_m_s
    for dv in (0.0, 0.01, -0.01, 0.02, -0.02):
        for factor in (1.0, 0.98, 1.02):
            c = max(ctf * factor, 1e-6)
            sim_cfg = cfg.with_overrides({**{k: c for k in keys}, "stop.t_end_s": duration,
                                          "stop.stop_on_backward_whirl": False,
                                          "initial_state.vx_m_s": vx0 + dv})
            got = _bias_try(sim_cfg, rate, c, reasons)
            if got is not None:
                return got
    raise ValueError("the bias check's simulations of the case give no steady forward whirl ("
                     + "; ".join(reasons[:3]) + (" …" if len(reasons) > 3 else "") + ")")


def _bias_try(sim_cfg: Config, rate: float, c: float, reasons: list[str]) -> float | None:
    """The route's bias on one simulated record (None, with the reason, where it gives none)."""
    from .api import simulate
    from .record import synth_record

    sim = simulate(sim_cfg)
    if not sim.summary.get("valid_result", False):
        reasons.append(f"c_Tf = {c:.4g}: not a valid result")
        return None
    try:
        got = direct_friction_torque_coefficient(synth_record(sim, rate), sim_cfg).estimate
    except ValueError as exc:
        reasons.append(f"c_Tf = {c:.4g}: {exc}")
        return None
    return got - c
