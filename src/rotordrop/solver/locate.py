"""Event location on a step's dense output: the first zero of an event function (Illinois
regula falsi), and a grazing double crossing of a contact function inside a step whose ends
agree (the cubic Hermite estimate from the end values and rates, then Brent's minimiser)."""

from __future__ import annotations

import numpy as np

from .._jit import njit
from .contract import events, rhs
from .dopri import dense_state
from .layout import ST_RHS

EVENT_XTOL = 1e-11
# The grazing search (Brent) stops at this θ-tolerance.
GRAZING_XTOL = 1e-3
GOLDEN = 0.3819660112501051


@njit(cache=True, borrowed=True, error_model="numpy")
def locate_event(
    model, peak_obs: np.ndarray, ev: int, t: float, h: float, y: np.ndarray, K: np.ndarray,
    mode: np.ndarray, p: np.ndarray, g_lo: float, g_hi: float, b_hi: float, ys: np.ndarray,
    dys: np.ndarray, os: np.ndarray, gs: np.ndarray, work: np.ndarray, stats: np.ndarray,
    v_b: np.ndarray,
) -> tuple[float, bool]:
    """θ ∈ (0, b_hi] just past the first zero of event ``ev`` (Illinois regula falsi), and
    whether ``v_b`` holds the peak channels there (False: the search never moved b_hi)."""
    a = 0.0
    b = b_hi
    fa = g_lo
    fb = g_hi
    side = 0
    moved = False
    tol = EVENT_XTOL * max(1.0, abs(t)) / max(h, 1e-300)
    for _ in range(100):
        if b - a <= tol:
            break
        c = b - fb * (b - a) / (fb - fa) if fb != fa else 0.5 * (a + b)
        if not (a < c < b):
            c = 0.5 * (a + b)
        dense_state(model, y, K, h, c, ys)
        rhs(model, t + c * h, ys, mode, p, dys, os, work)
        stats[ST_RHS] += 1.0
        events(model, ys, mode, p, os, gs)
        fc = gs[ev]
        if fc > 0.0:
            a = c
            fa = fc
            if side == -1:
                fb *= 0.5
            side = -1
        else:
            b = c
            fb = fc
            moved = True
            for j in range(peak_obs.size):
                v_b[j] = abs(os[peak_obs[j]])
            if side == 1:
                fa *= 0.5
            side = 1
    return b, moved


@njit(cache=True, borrowed=True, error_model="numpy")
def _minus_contact(
    model, k: int, t0: float, h: float, y0: np.ndarray, K: np.ndarray, mode: np.ndarray,
    p: np.ndarray, theta: float, ys: np.ndarray, dys: np.ndarray, os: np.ndarray, gs: np.ndarray,
    work: np.ndarray, stats: np.ndarray,
) -> float:
    """−g_k at θ on the step's dense output (the grazing search maximises it)."""
    dense_state(model, y0, K, h, theta, ys)
    rhs(model, t0 + theta * h, ys, mode, p, dys, os, work)
    stats[ST_RHS] += 1.0
    events(model, ys, mode, p, os, gs)
    return -gs[k]


@njit(cache=True, borrowed=True, error_model="numpy")
def deepest_point(
    model, k: int, t0: float, h: float, y0: np.ndarray, K: np.ndarray, mode: np.ndarray,
    p: np.ndarray, x0: float, ys: np.ndarray, dys: np.ndarray, os: np.ndarray, gs: np.ndarray,
    work: np.ndarray, stats: np.ndarray,
) -> tuple[float, float]:
    """(θ, g_k) at the minimum of contact function k inside the step (Brent 1973: golden section
    with parabolic steps), started at the Hermite estimate x0. Both ends are known to be > 0."""
    a = 0.0
    b = 1.0
    x = min(max(x0, 0.0), 1.0)
    fx = _minus_contact(model, k, t0, h, y0, K, mode, p, x, ys, dys, os, gs, work, stats)
    w = x
    v = x
    fw = -fx
    fv = -fx
    fxm = -fx
    d = 0.0
    e = 0.0
    for _ in range(60):
        m = 0.5 * (a + b)
        tol1 = GRAZING_XTOL + 1e-12
        tol2 = 2.0 * tol1
        if abs(x - m) <= tol2 - 0.5 * (b - a):
            break
        parabolic = False
        if abs(e) > tol1:
            r = (x - w) * (fxm - fv)
            q = (x - v) * (fxm - fw)
            pp = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                pp = -pp
            q = abs(q)
            if abs(pp) < abs(0.5 * q * e) and pp > q * (a - x) and pp < q * (b - x):
                e = d
                d = pp / q
                u = x + d
                if u - a < tol2 or b - u < tol2:
                    d = tol1 if x < m else -tol1
                parabolic = True
        if not parabolic:
            e = (a - x) if x >= m else (b - x)
            d = GOLDEN * e
        u = x + d if abs(d) >= tol1 else x + (tol1 if d > 0.0 else -tol1)
        u = min(max(u, 0.0), 1.0)
        fu = -_minus_contact(model, k, t0, h, y0, K, mode, p, u, ys, dys, os, gs, work, stats)
        if fu <= fxm:
            if u >= x:
                a = x
            else:
                b = x
            v = w
            fv = fw
            w = x
            fw = fxm
            x = u
            fxm = fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v = w
                fv = fw
                w = u
                fw = fu
            elif fu <= fv or v == x or v == w:
                v = u
                fv = fu
    return x, fxm


@njit(cache=True, borrowed=True, error_model="numpy")
def grazing_crossing(
    model, peak_obs: np.ndarray, k: int, t: float, h: float, y: np.ndarray, K: np.ndarray,
    mode: np.ndarray, p: np.ndarray, g0: float, g1: float, d0: float, d1: float, margin: float,
    ys: np.ndarray, dys: np.ndarray, os: np.ndarray, gs: np.ndarray, work: np.ndarray,
    stats: np.ndarray, v_b: np.ndarray,
) -> tuple[float, bool]:
    """θ of a contact change of event ``k`` inside a step whose ends are both on the positive
    side (a graze), or 2.0 if there is none; with ``_locate``'s flag for ``v_b``.

    The cubic Hermite g(θ) from the end values and rates says where the minimum is; only when it
    comes within ``margin`` of zero is the true contact function searched on the dense output.
    """
    if not (d0 < 0.0 and d1 > 0.0):
        return 2.0, False
    # Hermite basis on [0, 1] with slopes h·ġ; the derivative is a quadratic in θ.
    m0 = h * d0
    m1 = h * d1
    a2 = 6.0 * g0 + 3.0 * m0 - 6.0 * g1 + 3.0 * m1
    a1 = -6.0 * g0 - 4.0 * m0 + 6.0 * g1 - 2.0 * m1
    a0 = m0
    th = -a0 / a1 if a2 == 0.0 else 0.5
    if a2 != 0.0:
        disc = a1 * a1 - 4.0 * a2 * a0
        if disc < 0.0:
            disc = 0.0
        sq = np.sqrt(disc)
        r1 = (-a1 - sq) / (2.0 * a2)
        r2 = (-a1 + sq) / (2.0 * a2)
        th = r1 if 0.0 < r1 < 1.0 else r2
    th = min(max(th, 0.0), 1.0)
    t2 = th * th
    t3 = t2 * th
    g_est = (
        (2.0 * t3 - 3.0 * t2 + 1.0) * g0
        + (t3 - 2.0 * t2 + th) * m0
        + (-2.0 * t3 + 3.0 * t2) * g1
        + (t3 - t2) * m1
    )
    if g_est > margin:
        return 2.0, False
    th_min, g_min = deepest_point(model, k, t, h, y, K, mode, p, th, ys, dys, os, gs, work, stats)
    if g_min > 0.0:
        return 2.0, False
    return locate_event(
        model, peak_obs, k, t, h, y, K, mode, p, g0, g_min, th_min, ys, dys, os, gs, work, stats, v_b
    )
