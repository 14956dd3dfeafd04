"""The contact forces of a recorded touchdown, reconstructed from the measured motion
(docs/estimate.md, "Contact forces"): F = M ẍ − the known forces, per auxiliary-bearing
station, with an uncertainty band.

A record's displacements are noisy, and differentiating them twice amplifies the noise by the
sampling rate squared, so the forces are not taken as differences. They are estimated as the
states of the rotor's own equations of motion instead: the rigid rotor of the case (model A's
AB-plane mass J_d/l² with its gyroscopic coupling J_p Ω/l², or model B's free rotor with its
centre of mass and tilts), driven by its gravity and unbalance (its magnitude the case's, its
phase unknown: a constant state of the filter, against the tachometer's integrated angle) and
by an unknown force at each station, each force an integrated random walk (its rate a white
noise of intensity q). A Kalman filter and a Rauch–Tung–Striebel smoother over the record give
each force's posterior mean and standard deviation at every sample (Rauch, Tung & Striebel
1965; the smoothing of a state-space model, e.g. Särkkä 2013, Bayesian Filtering and Smoothing,
§8.2).

The filter's bandwidth is the ratio of q to the sensors' noise (the noise given by the record,
or estimated from the differences of the displacements). It is chosen on the machine's own
case: its drop simulated, recorded at the record's rate and noise, and reconstructed with q on
a grid of half decades; the q of the smallest RMS error of the impacts' peaks is taken, and its
error widens the band (``calibrate_q``). A force can only act where the journal can touch its
bearing: q is switched on only where the measured eccentricity comes within 3 noise levels and
1 µm of the clearance (widened by 1 ms), and is 10⁻¹⁰ of it elsewhere, so that free flight
constrains the states and the impacts get the bandwidth.

The normal force of a station is −F · n, n the unit vector of the journal's smoothed position;
its band is ± its posterior standard deviation (1 σ), from the same covariance. Impacts are the
windows' stretches with a normal force above 3 σ; each gives its peak, the peak's time and σ.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .config import Config, stations
from .record import Record

LENGTH_UNIT_M = 1e-6  # the filter's states are scaled: µm, 0.1 ms, kN
TIME_UNIT_S = 1e-4
FORCE_UNIT_N = 1e3
Q_GRID = tuple(10.0 ** (k / 2) for k in range(-4, 7))  # the force-rate intensities tried
Q_OUTSIDE = 1e-10  # q where no contact can be (relative to the chosen q)
WINDOW_PAD_S = 1e-3
SEGMENT_SAMPLES = 4000  # the smoother's segments (bounded memory) and their overlap
OVERLAP_SAMPLES = 400


@dataclass
class Reconstruction:
    """Per station, the normal force F_n(t) (N) and its 1 σ; the impacts' peaks."""

    time_s: np.ndarray
    normal_force_N: dict[str, np.ndarray]
    normal_force_sd_N: dict[str, np.ndarray]
    impacts: dict[str, list[dict[str, float]]]
    q: float
    noise_m: float
    meta: dict[str, Any] = field(default_factory=dict)
    # A supported station's force on its support (what its mount passes to the frame), where
    # the record has that station's housing accelerometers
    support_force_N: dict[str, np.ndarray] = field(default_factory=dict)
    support_force_sd_N: dict[str, np.ndarray] = field(default_factory=dict)

    def frame(self):
        """The forces as a pandas DataFrame (time_s, normal_force_<station>_N, …_sd_N, and
        support_force_<station>_N, …_sd_N where there are)."""
        import pandas as pd

        cols: dict[str, np.ndarray] = {"time_s": self.time_s}
        for st in self.normal_force_N:
            cols[f"normal_force_{st}_N"] = self.normal_force_N[st]
            cols[f"normal_force_sd_{st}_N"] = self.normal_force_sd_N[st]
        for st in self.support_force_N:
            cols[f"support_force_{st}_N"] = self.support_force_N[st]
            cols[f"support_force_sd_{st}_N"] = self.support_force_sd_N[st]
        return pd.DataFrame(cols)

    def summary(self) -> dict[str, Any]:
        out = {"q": self.q, "noise_m": self.noise_m,
               "impacts": {st: list(v) for st, v in self.impacts.items()}, **self.meta}
        if self.support_force_N:
            out["support_force_max_N"] = {
                st: {"peak_N": float(f.max()),
                     "peak_sd_N": float(self.support_force_sd_N[st][int(np.argmax(f))]),
                     "peak_time_s": float(self.time_s[int(np.argmax(f))])}
                for st, f in self.support_force_N.items()}
        return out


@dataclass
class _Rotor:
    """The rotor's lateral equations as a linear system in its states s: ṡ = A(Ω) s + B f +
    b(t), with f the stations' forces (x, y per station) and the sensor planes' x, y = H s."""

    n: int
    A0: np.ndarray  # A without the gyroscopic part
    Ag: np.ndarray  # the gyroscopic part per unit Ω
    B: np.ndarray  # (n, 2 n_st)
    scale: np.ndarray  # each state's unit (SI) in the filter
    H: dict[str, np.ndarray]  # sensor plane → (2, n)
    known: Any  # Ω, θ → (n,) the known forces' part of ṡ (gravity)
    unbalance: Any  # Ω, θ → (n, n_u): ṡ per unbalance state (each U cos φ, U sin φ)
    unbalance_var: np.ndarray  # their prior variances: a phase unknown, U²/2 each
    unbalance_scale: np.ndarray  # their units (the magnitudes; 1 where there is none)
    point: Any  # height z → (2, n): the rotor's axis at z (x, y) from its states
    unbalance_case: np.ndarray  # the unbalance states the case's phases give


def _rotor(cfg: Config, record: Record, heights: dict[str, float]) -> _Rotor:
    m = cfg.machine
    r = m.rotor
    sts = stations(cfg)
    if getattr(m, "amb", None) is not None:
        raise ValueError("machine.amb: the reconstruction starts after the AMBs have failed; "
                         "cut the record at the failure and give the case without amb")
    if cfg.model == "rigid_3dof":
        h = sts[0].height_m
        me = r.transverse_inertia_kg_m2 / h ** 2
        gy = r.polar_inertia_kg_m2 / h ** 2
        A0 = np.zeros((4, 4))
        A0[0, 2] = A0[1, 3] = 1.0
        Ag = np.zeros((4, 4))
        Ag[2, 3], Ag[3, 2] = -gy / me, gy / me
        B = np.zeros((4, 2))
        B[2, 0] = B[3, 1] = 1.0 / me
        U = r.unbalance_kg_m

        def known(om: float, th: float) -> np.ndarray:
            return np.zeros(4)

        def unbalance(om: float, th: float) -> np.ndarray:
            # U Ω² (cos(θ + φ), sin(θ + φ)) (Eq. 2.9) is linear in (U cos φ, U sin φ): its
            # columns are the unit unbalance's force at θ and at θ + π/2, over M_e
            c, s_ = _unit_unbalance(om, th)
            return np.array([[0, 0], [0, 0], [c[0], s_[0]], [c[1], s_[1]]]) / me

        # the AB point of a rotor pivoting about its centre: a plane at height z sees z/h of it
        def point(z: float) -> np.ndarray:
            return np.array([[z / h, 0, 0, 0], [0, z / h, 0, 0]], dtype=float)

        scale = np.array([LENGTH_UNIT_M] * 2 + [LENGTH_UNIT_M / TIME_UNIT_S] * 2)
        ph = r.unbalance_phase_rad
        return _Rotor(4, A0, Ag, B, scale, {k: point(z) for k, z in heights.items()}, known,
                      unbalance, np.array([U, U]) ** 2 / 2.0, np.array([U, U]), point,
                      U * np.array([math.cos(ph), math.sin(ph)]))
    if cfg.model != "rigid_5dof":
        raise ValueError(f"machine.model = {cfg.model!r}: the reconstruction has the rigid "
                         "rotor's equations (rigid_3dof, rigid_5dof)")
    # A station's support (its housing on a spring-damper) does not enter the rotor's own
    # equations: the contact force acts on the journal wherever the housing is.
    # s = (x0, y0, ψx, ψy, vx0, vy0, ωx, ωy); a station's point (x0 + h ψy, y0 − h ψx)
    mass, jd, jp = r.mass_kg, r.transverse_inertia_kg_m2, r.polar_inertia_kg_m2
    inv_m = 0.0 if r.center_of_mass_fixed else 1.0 / mass
    hs = np.array([st.height_m for st in sts])
    A0 = np.zeros((8, 8))
    for i in range(4):
        A0[i, i + 4] = 1.0
    Ag = np.zeros((8, 8))
    Ag[6, 7], Ag[7, 6] = -jp / jd, jp / jd
    B = np.zeros((8, 2 * len(sts)))
    for k, h in enumerate(hs):
        B[4, 2 * k] = B[5, 2 * k + 1] = inv_m
        B[6, 2 * k + 1] = -h / jd  # M_x = −Σ h f_y
        B[7, 2 * k] = h / jd  # M_y = Σ h f_x
    g = m.gravity_vector_m_s2
    es, uc = r.static_unbalance_kg_m, m.couple_unbalance

    def known(om: float, th: float) -> np.ndarray:
        out = np.zeros(8)
        out[4] = mass * g[0] * inv_m
        out[5] = mass * g[1] * inv_m
        return out

    def unbalance(om: float, th: float) -> np.ndarray:
        # the static unbalance's force at the centre (Eq. 2.9's form) and the couple's moment
        # (M_x, M_y) = (−F_y, F_x) of the same rotating vector, each linear in (U cos φ,
        # U sin φ): columns of the unit unbalance at θ and at θ + π/2
        c, s_ = _unit_unbalance(om, th)
        out = np.zeros((8, 4))
        out[4, 0], out[4, 1] = c[0] * inv_m, s_[0] * inv_m
        out[5, 0], out[5, 1] = c[1] * inv_m, s_[1] * inv_m
        out[6, 2], out[6, 3] = -c[1] / jd, -s_[1] / jd
        out[7, 2], out[7, 3] = c[0] / jd, s_[0] / jd
        return out

    reach = float(np.max(np.abs(hs)))
    scale = np.array([LENGTH_UNIT_M] * 2 + [LENGTH_UNIT_M / reach] * 2
                     + [LENGTH_UNIT_M / TIME_UNIT_S] * 2 + [LENGTH_UNIT_M / reach / TIME_UNIT_S] * 2)
    u_var, u_scale = np.array([es, es, uc, uc]) ** 2 / 2.0, np.array([es, es, uc, uc])
    ps, pc = r.static_unbalance_phase_rad, r.couple_phase
    u_case = np.array([es * math.cos(ps), es * math.sin(ps), uc * math.cos(pc),
                       uc * math.sin(pc)])
    keep, ukeep = np.arange(8), np.arange(4)
    if r.center_of_mass_fixed:
        # Its centre held, the rotor only tilts: the centre's states (and the static
        # unbalance, whose force the pivot takes) drop out, else the filter would carry
        # states no sensor can tell from the tilt.
        keep, ukeep = np.array([2, 3, 6, 7]), np.array([2, 3])
    sub = np.ix_(keep, keep)

    def point(z: float) -> np.ndarray:
        return np.array([[1, 0, 0, z, 0, 0, 0, 0], [0, 1, -z, 0, 0, 0, 0, 0]],
                        dtype=float)[:, keep]

    return _Rotor(keep.size, A0[sub], Ag[sub], B[keep], scale[keep],
                  {k: point(z) for k, z in heights.items()},
                  lambda om, th: known(om, th)[keep],
                  lambda om, th: unbalance(om, th)[np.ix_(keep, ukeep)],
                  u_var[ukeep], u_scale[ukeep], point, u_case[ukeep])


def _unit_unbalance(om: float, th: float) -> tuple[tuple[float, float], tuple[float, float]]:
    """The force of a unit unbalance at spin angle θ and at θ + π/2 (``unbalance_force``, the
    kernel's own, model.md Eq. 2.9)."""
    from .models.common.physics import unbalance_force

    return unbalance_force(1.0, om, th), unbalance_force(1.0, om, th + 0.5 * math.pi)


def _noise(record: Record) -> float:
    """The record's sensor noise: as given, else from the second differences of x (a smooth
    motion's are far below the noise at a touchdown record's rates): σ = MAD/0.6745/√6."""
    if record.noise_m is not None and record.noise_m > 0.0:
        return float(record.noise_m)
    return _white_noise_sd([x for xy in record.planes.values() for x in xy], 2)


def _white_noise_sd(channels: list[np.ndarray], order: int) -> float:
    """The white noise σ of channels whose own motion is smooth at their rate, from their
    ``order``-th differences (robust to the impacts): MAD/0.6745 over √(the differences'
    variance gain: 2 for the first, 6 for the second)."""
    d = np.concatenate([np.diff(c, order) for c in channels])
    gain = {1: 2.0, 2: 6.0}[order]
    return float(np.median(np.abs(d - np.median(d))) / 0.6745 / math.sqrt(gain))


def _windows(record: Record, cfg: Config, sigma: float) -> np.ndarray:
    """(N, n_st) True where station k's journal can touch (its eccentricity, the record mapped
    to the station's plane, within 3 σ and 1 µm of the clearance), widened by
    ``WINDOW_PAD_S``."""
    from scipy.ndimage import maximum_filter1d, uniform_filter1d

    from .record import station_planes

    at = station_planes(record, cfg)
    dt = float(np.median(np.diff(record.time_s)))
    pad = max(1, round(WINDOW_PAD_S / dt))
    out = []
    for st in stations(cfg):
        if st.support is not None:
            # Its housing moves, and the sensors see the journal against the frame: where the
            # bearing can touch is not known from them, so the window is the whole record.
            out.append(np.ones(record.time_s.size, dtype=bool))
            continue
        x, y = (uniform_filter1d(a, 5) for a in at.planes[st.name])
        near_wall = np.hypot(x, y) > st.clearance_m - 3.0 * sigma - 1e-6
        out.append(maximum_filter1d(near_wall.astype(np.int8), 2 * pad + 1) > 0)
    return np.stack(out, axis=1)


def _discrete(A: np.ndarray, Qc: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """(Φ, Q_d) of ṡ = A s + w, E[w wᵀ] = Qc δ, over dt (Van Loan 1978)."""
    from scipy.linalg import expm

    n = A.shape[0]
    M = np.zeros((2 * n, 2 * n))
    M[:n, :n] = -A
    M[:n, n:] = Qc
    M[n:, n:] = A.T
    E = expm(M * dt)
    phi = E[n:, n:].T
    Q = phi @ E[:n, n:]
    return phi, 0.5 * (Q + Q.T)


def spin_angle(record: Record, cfg: Config) -> np.ndarray:
    """The spin angle θ at each sample: the tachometer's speed integrated (trapezoidal) from
    the case's initial angle at the record's first sample."""
    om = record.spin_speed_rad_s
    theta = np.concatenate([[0.0], np.cumsum(0.5 * (om[1:] + om[:-1]) * np.diff(record.time_s))])
    return theta + cfg.initial_state.spin_angle_rad


def _run(rot: _Rotor, record: Record, cfg: Config, sigma: float, windows: np.ndarray, q: float,
         planes: list[str], phase_known: bool, theta: np.ndarray
         ) -> tuple[np.ndarray, np.ndarray]:
    """The filter and the smoother over the record: the smoothed states and covariances (SI)."""
    n_st = windows.shape[1]
    nf = 2 * n_st
    n0 = rot.n + 2 * nf  # the rotor's, the forces, their rates
    nu = rot.unbalance_var.size  # and the unbalances' (U cos φ, U sin φ): their phases unknown
    n = n0 + nu
    t = record.time_s
    N = t.size
    om = record.spin_speed_rad_s
    dt_all = np.diff(t)
    # scaled: s = D z, time in TIME_UNIT_S
    u_scale = np.where(rot.unbalance_scale > 0.0, rot.unbalance_scale, 1.0)
    D = np.concatenate([rot.scale, [FORCE_UNIT_N] * nf, [FORCE_UNIT_N / TIME_UNIT_S] * nf,
                        u_scale])
    H = np.vstack([np.hstack([rot.H[p], np.zeros((2, 2 * nf + nu))]) for p in planes]) * D
    y_all = np.vstack([np.vstack(record.planes[p]) for p in planes]).T  # (N, 2 n_planes)
    R = np.eye(H.shape[0]) * sigma ** 2
    z = np.zeros(n)
    # The first sample fixes the positions (a least-squares start), velocities free.
    u_var = rot.unbalance_var / u_scale ** 2
    if phase_known:  # the case's phases against the tachometer's angle: held to round-off
        z[n0:] = rot.unbalance_case / u_scale
        u_var = u_var * 1e-12
    P = np.diag(np.concatenate([np.full(rot.n, 1e6), np.full(nf, 1e-4), np.full(nf, 1e-4),
                                u_var]))
    P[: rot.n // 2, : rot.n // 2] = np.eye(rot.n // 2) * 1e2
    cache: dict[tuple, tuple[np.ndarray, np.ndarray]] = {}
    phi = np.eye(n)
    Q = np.zeros((n, n))
    zs = np.zeros((N, n))
    Ps = np.zeros((N, n, n))
    zp = np.zeros((N, n))
    Pp = np.zeros((N, n, n))
    Phis = np.zeros((N, n, n))
    for k in range(N):
        if k > 0:
            h = dt_all[k - 1]
            w = windows[k]
            key = (round(float(om[k - 1]), 1), round(h / TIME_UNIT_S, 9), tuple(w))
            if key not in cache:
                A = np.zeros((n0, n0))
                A[: rot.n, : rot.n] = rot.A0 + rot.Ag * om[k - 1]
                A[: rot.n, rot.n : rot.n + nf] = rot.B
                A[rot.n : rot.n + nf, rot.n + nf :] = np.eye(nf)
                Az = (A / D[:n0, None]) * D[None, :n0] * TIME_UNIT_S
                Qc = np.zeros((n0, n0))
                for j in range(n_st):
                    qj = q if w[j] else q * Q_OUTSIDE
                    for i in (rot.n + nf + 2 * j, rot.n + nf + 2 * j + 1):
                        Qc[i, i] = qj
                cache[key] = _discrete(Az, Qc, h / TIME_UNIT_S)
            phi0, Q0 = cache[key]
            phi[:n0, :n0] = phi0
            Q[:n0, :n0] = Q0
            hz = h / TIME_UNIT_S
            b = np.concatenate([rot.known(float(om[k - 1]), float(theta[k - 1])),
                                np.zeros(2 * nf)]) / D[:n0] * TIME_UNIT_S
            # the known forces and the unbalances over the step by the trapezoidal rule (they
            # change little over a sample); the unbalances' columns of the step
            Bu = np.zeros((n0, nu))
            Bu[: rot.n] = rot.unbalance(float(om[k - 1]), float(theta[k - 1]))
            Bu = Bu / D[:n0, None] * u_scale[None, :] * TIME_UNIT_S
            phi[:n0, n0:] = 0.5 * hz * (Bu + phi0 @ Bu)
            z = phi @ z
            z[:n0] += 0.5 * hz * (b + phi0 @ b)
            P = phi @ P @ phi.T + Q
            Phis[k] = phi  # a copy into the array: phi itself is reused
        zp[k] = z
        Pp[k] = P
        S = H @ P @ H.T + R
        innov = y_all[k] - H @ z
        K = np.linalg.solve(S, H @ P).T
        z = z + K @ innov
        P = P - K @ S @ K.T
        P = 0.5 * (P + P.T)
        zs[k] = z
        Ps[k] = P
    for k in range(N - 2, -1, -1):
        C = np.linalg.solve(Pp[k + 1], Phis[k + 1] @ Ps[k]).T
        zs[k] = zs[k] + C @ (zs[k + 1] - zp[k + 1])
        Ps[k] = Ps[k] + C @ (Ps[k + 1] - Pp[k + 1]) @ C.T
    return zs * D, Ps * D[None, :, None] * D[None, None, :]


def _smoothed(rot: _Rotor, record: Record, cfg: Config, sigma: float, windows: np.ndarray,
              q: float, planes: list[str], phase_known: bool = False
              ) -> tuple[np.ndarray, np.ndarray]:
    """The smoothed states and the forces' covariances (their block alone), segment by
    segment: ``SEGMENT_SAMPLES`` each, overlapping by ``OVERLAP_SAMPLES`` on either side,
    whose ends (the filter settling) are dropped; so that the filter's memory is bounded and
    what is kept per sample is small, whatever the record's length."""
    N = record.time_s.size
    nf = 2 * windows.shape[1]
    f0 = rot.n  # the force states' place
    zs_all = ps_all = None
    theta = spin_angle(record, cfg)
    start = 0
    while start < N:
        stop = min(N, start + SEGMENT_SAMPLES)
        a, b = max(0, start - OVERLAP_SAMPLES), min(N, stop + OVERLAP_SAMPLES)
        part = record.sliced(a, b)
        zs, Ps = _run(rot, part, cfg, sigma, windows[a:b], q, planes, phase_known, theta[a:b])
        if zs_all is None:
            zs_all = np.zeros((N, zs.shape[1]))
            ps_all = np.zeros((N, nf, nf))
        zs_all[start:stop] = zs[start - a : stop - a]
        ps_all[start:stop] = Ps[start - a : stop - a, f0 : f0 + nf, f0 : f0 + nf]
        start = stop
    return zs_all, ps_all


def reconstruct_forces(record: Record, cfg: Config, *, q: float | None = None,
                       unbalance_phase_known: bool = False) -> Reconstruction:
    """Each station's contact normal force from the record's motion (module docstring).

    ``unbalance_phase_known``: the unbalances' phases are the case's, against the spin angle
    the tachometer gives from the case's initial angle at the record's first sample (a
    keyphasor and a balancing record); else they are unknown. In a whirl synchronous with the
    spin, the contact force and the unbalance turn together, and only a known phase tells them
    apart (docs/estimate.md, "Contact forces")."""
    heights = plane_heights(record, cfg)
    rot = _rotor(cfg, record, heights)
    sigma = _noise(record)
    planes = list(record.planes)
    if cfg.model == "rigid_5dof" and len(planes) < 2 and not cfg.machine.rotor.center_of_mass_fixed:
        raise ValueError("a free rotor's forces need two sensor planes (its centre and its tilt)")
    windows = _windows(record, cfg, sigma)
    calib: dict[str, Any] = {}
    if q is None:
        q, calib = calibrate_q(cfg, record.rate_hz, sigma, planes, heights,
                               unbalance_phase_known)
    zs, Ps = _smoothed(rot, record, cfg, sigma, windows, q, planes, unbalance_phase_known)
    sts = stations(cfg)
    fn, sd, impacts = {}, {}, {}
    fs, fs_sd = {}, {}
    # the unbalance's bound (unknown phase): the smoothed unbalance states follow the forces'
    confounded = (unbalance_bound(cfg, zs[:, rot.n + 4 * len(sts):])
                  * record.spin_speed_rad_s[:, None] ** 2)
    for k, st in enumerate(sts):
        # the journal's point at the station: the smoothed rotor states through H
        i = rot.n + 2 * k
        if st.support is None:
            pos = zs[:, : rot.n] @ rot.point(st.height_m).T
        else:
            # The housing moves (by more than the clearance on a soft mount), so the journal's
            # place against the frame does not give the contact's normal: the force's own
            # direction does, |F| = F_n √(1 + (friction/F_n)²), high by at most √(1 + μ²) − 1
            # (0.5 % at μ = 0.1).
            pos = -zs[:, i : i + 2]
        rr = np.hypot(pos[:, 0], pos[:, 1])
        nx, ny = pos[:, 0] / np.maximum(rr, 1e-300), pos[:, 1] / np.maximum(rr, 1e-300)
        f = -(zs[:, i] * nx + zs[:, i + 1] * ny)
        j = 2 * k  # in the forces' block
        var = nx * nx * Ps[:, j, j] + ny * ny * Ps[:, j + 1, j + 1] + 2 * nx * ny * Ps[:, j, j + 1]
        s = np.sqrt(np.maximum(var, 0.0))
        if calib:  # the calibration's own peak error, in quadrature
            s = np.hypot(s, calib["peak_error_rms"] * np.maximum(f, 0.0))
        # An impact stands out of the filter's own band: 3 σ of a signed normal force, 5 σ of a
        # magnitude (a supported station's |F|, whose Rayleigh tail at 3 σ would be noise at
        # 1 % of the samples; at 5 σ it is 4·10⁻⁶).
        s_detect = s if st.support is None else s * (5.0 / 3.0)
        if not unbalance_phase_known:
            # A whirl synchronous with the spin trades contact force for unbalance, and the
            # random-walk model's covariance does not see it: a bound on that trade
            # (``unbalance_bound``) is added where a force can act, as 1 σ.
            s = np.where(windows[:, k], np.hypot(s, confounded[:, k]), s)
        fn[st.name], sd[st.name] = f, s
        impacts[st.name] = _impacts(record.time_s, f, s, windows[:, k], s_detect)
        if st.support is not None and st.name in record.housing_acceleration_m_s2:
            fs[st.name], fs_sd[st.name] = _support_force(
                st.support.mass_kg, record.housing_acceleration_m_s2[st.name],
                cfg.machine.gravity_vector_m_s2,
                zs[:, i : i + 2], Ps[:, j : j + 2, j : j + 2],
                calib.get("peak_error_rms", 0.0))
            if not unbalance_phase_known:
                fs_sd[st.name] = np.hypot(fs_sd[st.name], confounded[:, k])
    meta = {"model": cfg.model, "planes": planes, "q_grid": list(Q_GRID), "band": "1 sigma",
            "calibration": calib, "unbalance_phase_known": unbalance_phase_known}
    if supported := [st.name for st in sts if st.support is not None]:
        meta["whole_record_windows"] = supported
    return Reconstruction(record.time_s, fn, sd, impacts, float(q), sigma, meta, fs, fs_sd)


def unbalance_bound(cfg: Config, estimated: np.ndarray) -> np.ndarray:
    """(N, n_st): per sample and station, a bound (kg m; times Ω² a force) on how much of the
    unbalance a smoother with its phase unknown may have taken for contact force, or the
    other way. The unbalance states' error is at most ‖Û‖ + U (the estimate's magnitude and
    the case's), by the triangle inequality; a station carries its share of the unbalances'
    force and moment at the worst of their phases. Model A: the AB-plane unbalance. Model B
    with its centre held: the couple over the station's height; free: the static unbalance and
    the couple over the stations' least spacing (the static one's arm the largest height).
    ``estimated``: the smoothed unbalance states (N, n_u), in kg m (kg m² for the couple)."""
    r = cfg.machine.rotor
    hs = np.array([st.height_m for st in stations(cfg)])
    mag = lambda a: np.hypot(a[:, 0], a[:, 1])  # noqa: E731
    if cfg.model == "rigid_3dof":
        return np.repeat((mag(estimated) + r.unbalance_kg_m)[:, None], hs.size, axis=1)
    uc = mag(estimated[:, -2:]) + cfg.machine.couple_unbalance
    if r.center_of_mass_fixed:
        return uc[:, None] / np.abs(hs)[None, :]
    es = mag(estimated[:, :2]) + r.static_unbalance_kg_m
    if hs.size == 1:
        return (es + uc / abs(hs[0]))[:, None]
    arm = float(np.max(np.abs(hs)))
    gaps = [min(abs(h - g) for j, g in enumerate(hs) if j != k) for k, h in enumerate(hs)]
    return np.stack([(uc + es * arm) / g for g in gaps], axis=1)


def _support_force(mass: float, accel: tuple[np.ndarray, np.ndarray], gravity: np.ndarray,
                   f: np.ndarray, P: np.ndarray, rel: float) -> tuple[np.ndarray, np.ndarray]:
    """The force a station's support carries, |m_h (a_h − g⊥) + F|, and its 1 σ: the housing's
    own equation (model.md §2.1, Eq. 2.3s), m_h a_h = F_s − F + m_h g⊥, with F the contact
    force on the journal (reconstructed, covariance P), a_h the housing's acceleration (the
    record's accelerometers: its motion's, as a synthetic record's; a DC accelerometer reads
    a_h − g) and g⊥ gravity's lateral part. Their noise is taken from the accelerations' first
    differences (σ = MAD/0.6745/√2) and enters as m_h σ_a; the calibration's relative error
    ``rel`` on the contact force's part."""
    ax, ay = accel
    sx = mass * (ax - gravity[0]) + f[:, 0]
    sy = mass * (ay - gravity[1]) + f[:, 1]
    mag = np.hypot(sx, sy)
    ux, uy = sx / np.maximum(mag, 1e-300), sy / np.maximum(mag, 1e-300)
    var = ux * ux * P[:, 0, 0] + uy * uy * P[:, 1, 1] + 2 * ux * uy * P[:, 0, 1]
    sigma_a = _white_noise_sd([ax, ay], 1)
    contact = np.abs(ux * f[:, 0] + uy * f[:, 1])
    sd = np.sqrt(np.maximum(var, 0.0) + (mass * sigma_a) ** 2 + (rel * contact) ** 2)
    return mag, sd


def peak_errors(reconstruction: Reconstruction, result) -> dict[str, np.ndarray]:
    """Per station, the relative error of the reconstructed peak of each of a run's logged
    radial contacts above a fifth of its largest (the largest F_n within the contact, 0.3 ms
    either side): what the reconstruction is scored by against a simulation."""
    from .models.common import layout as L
    from .models.common.layout import station_slot

    ds = result.dataset
    t = reconstruction.time_s
    out = {}
    for k, st in enumerate(reconstruction.normal_force_N):
        sel = ds["contact_channel"].values == L.CONTACT_CHANNELS.index(station_slot("radial", k))
        on = ds["contact_onset_time"].values[sel]
        end = ds["contact_end_time"].values[sel]
        peak = ds["contact_peak_force"].values[sel]
        f = reconstruction.normal_force_N[st]
        errs = []
        for a, b, p in zip(on, end, peak, strict=True):
            if p < 0.2 * peak.max(initial=0.0) or a < t[0] + 1e-3 or b > t[-1] - 2e-3:
                continue
            m = (t >= a - 3e-4) & (t <= b + 3e-4)
            if m.any():
                errs.append(float(f[m].max()) / p - 1.0)
        out[st] = np.asarray(errs)
    return out


def calibrate_q(cfg: Config, rate_hz: float, noise_m: float, planes: list[str],
                heights: dict[str, float], unbalance_phase_known: bool = False
                ) -> tuple[float, dict[str, Any]]:
    """The force-rate intensity q for a record at ``rate_hz`` with ``noise_m``, chosen on the
    machine's own case: its drop simulated over 0.3 s, recorded at that rate and noise at the
    record's planes, reconstructed with every q of ``Q_GRID``; the q of the smallest RMS
    relative error of the impacts' peaks. Its errors come with it (``peak_error_rms``, the
    median and the largest), and widen the band."""
    from .api import simulate
    from .record import synth_record

    sim_cfg = cfg.with_overrides({"stop.t_end_s": min(cfg.stop.t_end_s, 0.3),
                                  "output.rate_hz": max(4.0 * rate_hz, 100_000.0),
                                  "stop.stop_on_backward_whirl": False})
    sim = simulate(sim_cfg)
    syn = synth_record(sim, rate_hz, noise_m, seed=20, quantum_m=0.0)
    sts = {st.name: st.height_m for st in stations(cfg)}
    # the record's planes, as the case's stations see them (the run's planes are the stations')
    syn = Record(syn.time_s, syn.spin_speed_rad_s, _planes_at(syn, sts, heights, planes, cfg),
                 noise_m, {"plane_heights": heights})
    best, table = None, {}
    for q in Q_GRID:
        rec = reconstruct_forces(syn, sim_cfg, q=q, unbalance_phase_known=unbalance_phase_known)
        errs = np.concatenate(list(peak_errors(rec, sim).values()))
        if errs.size == 0:
            continue
        rms = float(np.sqrt(np.mean(errs ** 2)))
        table[q] = {"rms": rms, "median": float(np.median(errs)),
                    "max_abs": float(np.max(np.abs(errs))), "n": int(errs.size)}
        if best is None or rms < table[best]["rms"]:
            best = q
    if best is None:
        raise ValueError("the case's own drop has no impact to calibrate the reconstruction on")
    return best, {"q": best, "peak_error_rms": table[best]["rms"],
                  "peak_error_median": table[best]["median"],
                  "peak_error_max_abs": table[best]["max_abs"], "n_impacts": table[best]["n"],
                  "by_q": {f"{q:g}": v for q, v in table.items()}}


def _planes_at(syn: Record, station_heights: dict[str, float], heights: dict[str, float],
               planes: list[str], cfg: Config) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """A run's station-plane motion seen at the record's sensor planes (the rigid rotor's line
    through the stations, ``record.line_weights``)."""
    from .record import line_weights, pivots

    names = list(station_heights)
    W = line_weights(np.array([station_heights[n] for n in names]),
                     np.array([heights[p] for p in planes]), pivots(cfg))
    xs = np.vstack([syn.planes[n][0] for n in names])
    ys = np.vstack([syn.planes[n][1] for n in names])
    return {p: (w @ xs, w @ ys) for p, w in zip(planes, W, strict=True)}


def _impacts(t: np.ndarray, f: np.ndarray, s: np.ndarray, window: np.ndarray,
             s_detect: np.ndarray) -> list[dict[str, float]]:
    """The stretches of a window with F_n above 3 ``s_detect`` (the filter's own band: the
    unknown unbalance phase's bound, slow as the spin, hides no impact): each one's peak, its
    time and σ there (the whole band's)."""
    out = []
    above = window & (f > 3.0 * np.maximum(s_detect, 1e-300))
    edges = np.flatnonzero(np.diff(np.r_[0, above.astype(np.int8), 0]))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        i = a + int(np.argmax(f[a:b]))
        out.append({"onset_s": float(t[a]), "end_s": float(t[b - 1]), "peak_time_s": float(t[i]),
                    "peak_N": float(f[i]), "peak_sd_N": float(s[i])})
    return out


def plane_heights(record: Record, cfg: Config) -> dict[str, float]:
    """Each sensor plane's signed height above the centre of mass: its own (``height_m`` of
    the record's ``[record]`` planes), else that of the station it is named after."""
    by_station = {st.name: st.height_m for st in stations(cfg)}
    own = record.meta.get("plane_heights", {})
    out = {}
    for p in record.planes:
        if p in own and own[p] is not None:
            out[p] = float(own[p])
        elif p in by_station:
            out[p] = by_station[p]
        else:
            raise ValueError(f"record plane {p!r}: no station of that name and no height_m "
                             f"(the stations: {', '.join(by_station)})")
    return out
