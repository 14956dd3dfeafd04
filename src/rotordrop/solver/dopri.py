"""Dormand & Prince (1980) RK5(4)7M: one step, its error estimate and Shampine's (1986)
continuous extension (the paper's "RK4(5)", as in MATLAB ``ode45`` and SciPy ``RK45``), in the
inertial frame or in coordinates turning about the spin axis (``rk_step``)."""

from __future__ import annotations

import numpy as np

from .._jit import njit
from .buffers import copy_into
from .contract import rhs, wiring_of

# Dormand & Prince (1980), RK5(4)7M: nodes, coefficients, fifth-order weights and the error
# weights b − b̂.
DP_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0])
DP_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0.0],
        [35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
    ]
)
DP_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0.0])
DP_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
# Shampine (1986) continuous extension: y(t + θh) = y + h Σ_i K_i Σ_j P_ij θ^(j+1).
DP_P = np.array(
    [
        [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
        [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
        [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ]
)


# The step record ``K`` (N_ROWS × n): the 7 stages, in the step's own coordinates; the derivative
# at the step's end in the inertial frame (the next step's first stage); the rate of the step's
# rotating coordinates (ROW_FRAME, first entry; 0 for the inertial frame).
N_ROWS = 9
FSAL = 7
ROW_FRAME = 8


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def _rotate_pairs(fr: np.ndarray, v: np.ndarray, c: float, s: float) -> None:
    """Turn each lateral pair (x, y) of ``v`` by the angle whose cosine and sine are c, s."""
    for k in range(1, fr.size, 2):
        i = fr[k]
        j = fr[k + 1]
        a = v[i]
        b = v[j]
        v[i] = c * a - s * b
        v[j] = s * a + c * b


@njit(cache=True, borrowed=True, error_model="numpy")
def dense_state(model, y0: np.ndarray, K: np.ndarray, h: float, theta: float, out: np.ndarray) -> None:
    """Shampine's interpolant at t0 + θh into ``out`` (in the inertial frame)."""
    t1 = theta
    t2 = theta * theta
    t3 = t2 * theta
    t4 = t3 * theta
    n = y0.size
    for i in range(n):
        s = 0.0
        for k in range(7):
            q = DP_P[k, 0] * t1 + DP_P[k, 1] * t2 + DP_P[k, 2] * t3 + DP_P[k, 3] * t4
            if q != 0.0:
                s += K[k, i] * q
        out[i] = y0[i] + h * s
    omega = K[ROW_FRAME, 0]
    if omega != 0.0:
        phi = omega * theta * h
        _rotate_pairs(wiring_of(model).frame, out, np.cos(phi), np.sin(phi))


@njit(cache=True, borrowed=True, error_model="numpy")
def rk_step(
    model, t: float, y: np.ndarray, f: np.ndarray, h: float, mode: np.ndarray, p: np.ndarray,
    K: np.ndarray, ytmp: np.ndarray, ynew: np.ndarray, o: np.ndarray, work: np.ndarray,
    omega: float, yf: np.ndarray,
) -> None:
    """One DP5 step: stages in K (K[0] = f), the fifth-order solution in ``ynew``; ``ytmp`` ends
    holding it in the step's coordinates (what the error's scale is taken from).

    With ``omega`` ≠ 0 the step is taken in coordinates that coincide with the inertial ones at
    t and turn at the rate ``omega`` (rad/s) about the spin axis: z = R(−ω(τ − t)) y on each
    lateral pair of ``wiring_of(model).frame``, so ż = R(−ω(τ − t)) f − ω J z. This is an exact
    change of variables, for any model and any ω; it is chosen because a whirl synchronous with
    the spin is a fixed point in it, where the error estimate lets the steps grow. ``yf`` is
    scratch for the stages' points in the inertial frame.

    The last stage is evaluated at (t + h, ynew): ``K[FSAL]`` holds the inertial derivative there
    and ``o`` the observables.
    """
    n = y.size
    fr = wiring_of(model).frame
    rotating = omega != 0.0
    copy_into(K[0], f)
    if rotating:
        for k in range(1, fr.size, 2):
            K[0, fr[k]] += omega * y[fr[k + 1]]
            K[0, fr[k + 1]] -= omega * y[fr[k]]
    K[ROW_FRAME, 0] = omega
    for s in range(1, 7):
        # The stage's coefficients, once per stage (the entries from the s-th on are 0).
        a0 = DP_A[s, 0]
        a1 = DP_A[s, 1]
        a2 = DP_A[s, 2]
        a3 = DP_A[s, 3]
        a4 = DP_A[s, 4]
        a5 = DP_A[s, 5]
        for i in range(n):
            acc = 0.0
            if a0 != 0.0:
                acc += a0 * K[0, i]
            if a1 != 0.0:
                acc += a1 * K[1, i]
            if a2 != 0.0:
                acc += a2 * K[2, i]
            if a3 != 0.0:
                acc += a3 * K[3, i]
            if a4 != 0.0:
                acc += a4 * K[4, i]
            if a5 != 0.0:
                acc += a5 * K[5, i]
            ytmp[i] = y[i] + h * acc
        dst = K[FSAL] if s == 6 else K[s]
        if not rotating:
            if s == 6:
                copy_into(ynew, ytmp)
            rhs(model, t + DP_C[s] * h, ytmp, mode, p, dst, o, work)
            continue
        phi = omega * DP_C[s] * h
        c = np.cos(phi)
        sn = np.sin(phi)
        copy_into(yf, ytmp)
        _rotate_pairs(fr, yf, c, sn)
        if s == 6:
            copy_into(ynew, yf)
        rhs(model, t + DP_C[s] * h, yf, mode, p, dst, o, work)
        if s == 6:
            copy_into(K[6], dst)
        # The stage's derivative in the step's coordinates: R(−φ) f − ω J z.
        for k in range(1, fr.size, 2):
            i = fr[k]
            j = fr[k + 1]
            a = K[s, i]
            b = K[s, j]
            K[s, i] = c * a + sn * b + omega * ytmp[j]
            K[s, j] = -sn * a + c * b - omega * ytmp[i]
    if not rotating:
        copy_into(K[6], K[FSAL])


@njit(cache=True, borrowed=True, error_model="numpy", inline="always")
def _error_sum(K: np.ndarray, h: float, y: np.ndarray, ynew: np.ndarray, atol: np.ndarray,
               rtol: float, i0: int, i1: int, acc: float) -> float:
    """``acc`` plus the squared scaled errors of the states i0 … i1 − 1."""
    for i in range(i0, i1):
        e = 0.0
        for k in range(7):
            if DP_E[k] != 0.0:
                e += DP_E[k] * K[k, i]
        e *= h
        sc = atol[i] + rtol * max(abs(y[i]), abs(ynew[i]))
        acc += (e / sc) ** 2
    return acc


@njit(cache=True, borrowed=True, error_model="numpy")
def error_norm(
    K: np.ndarray, h: float, y: np.ndarray, ynew: np.ndarray, atol: np.ndarray, rtol: float,
    n_err: int, tail0: int = 0, tail1: int = 0,
) -> float:
    """RMS norm of the embedded error estimate over the error-controlled states: the prefix
    [0, n_err) and the tail [tail0, tail1) (empty unless a case appends controlled states)."""
    acc = _error_sum(K, h, y, ynew, atol, rtol, 0, n_err, 0.0)
    if tail1 <= tail0:
        return np.sqrt(acc / n_err)
    acc = _error_sum(K, h, y, ynew, atol, rtol, tail0, tail1, acc)
    return np.sqrt(acc / (n_err + tail1 - tail0))
