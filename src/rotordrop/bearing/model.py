"""User-facing ball-bearing objects: a single row and a duplex back-to-back pair.

Geometry and materials are validated once; the Hertz constants, ratings and the flat kernel
block are derived from them and cached. Forces come from the compiled kernels in
:mod:`.loads`, so the calculator, the tests and the touchdown solver share one implementation.
"""

from __future__ import annotations

from functools import cached_property
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from . import hertz
from .layout import (
    R_AA0,
    R_ALPHA0,
    R_AR0,
    R_C0,
    R_DM,
    R_EPS_MODE,
    R_F0,
    R_FY,
    R_FZ,
    R_KN,
    R_NU,
    R_P1_MODE,
    R_Q_LIMIT,
    R_SG,
    R_SG_LIMIT,
    R_X0,
    R_Y0,
    R_Z,
    ROW_SIZE,
)
from .ratings import CatalogueOrISO, dynamic_load_rating_iso281, static_load_rating_iso76


def _loads():
    """The compiled force kernels (numba), imported on first use: validating a case needs the
    bearing's geometry, not its kernels."""
    from . import loads

    return loads


def _torque():
    from . import torque

    return torque

Method = Literal["sjovall", "per_ball"]
_METHOD = {"sjovall": 0, "per_ball": 1}

# Palmgren f0 for ball bearings by lubrication (Harris & Kotzalas 2007, friction chapter, as
# recalled in model.md §7.1: verify against the book before a design release).
PALMGREN_F0: dict[str, dict[str, float]] = {
    "angular_contact": {"grease": 2.0, "oil_mist": 1.7, "oil_bath": 3.3, "vertical_oil_jet": 6.6},
    "deep_groove": {"grease": 1.35, "oil_mist": 1.0, "oil_bath": 2.0, "vertical_oil_jet": 4.0},
}
# Palmgren (z, y) of f1 = z (P0/C0)^y (model.md §7.1 table).
PALMGREN_ZY: dict[str, tuple[float, float]] = {
    "angular_contact": (0.001, 0.33),
    "deep_groove": (0.0005, 0.55),
}
# ISO 76 static factors (X0, Y0) (model.md §7.1: deep groove 0.6/0.5; angular contact at 15°).
ISO76_X0Y0: dict[str, tuple[float, float]] = {
    "angular_contact": (0.5, 0.46),
    "deep_groove": (0.6, 0.5),
}


def _finite(name: str, value: float) -> None:
    if not np.isfinite(value):
        raise ValueError(f"{name} must be finite, got {value!r}")


class BallBearing(CatalogueOrISO, BaseModel):
    """One row of an angular-contact or deep-groove ball bearing (SI units).

    Parameters mirror the catalogue and Harris & Kotzalas (2007) geometry. Optional ``ball_*``
    materials make a hybrid bearing (e.g. Si₃N₄ balls: 310 GPa, 0.26). When no catalogue
    rating is given, C and C0 are ISO 281 / ISO 76 estimates and flagged as such.

    Examples
    --------
    >>> b = BallBearing(ball_diameter_m=7.938e-3, n_balls=32, pitch_diameter_m=0.1125,
    ...                 inner_conformity=0.52, outer_conformity=0.53,
    ...                 contact_angle_rad=0.2618)
    >>> round(b.load_deflection_constant / 1e9, 2)
    8.7
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    ball_diameter_m: float = Field(gt=0.0, description="ball diameter D")
    n_balls: int = Field(ge=3, le=10_000, description="number of balls Z in the row")
    pitch_diameter_m: float = Field(gt=0.0, description="pitch diameter d_m")
    inner_conformity: float = Field(gt=0.5, lt=1.0, description="f_i = r_i / D")
    outer_conformity: float = Field(gt=0.5, lt=1.0, description="f_o = r_o / D")
    contact_angle_rad: float = Field(
        ge=0.0, lt=np.pi / 2, description="free contact angle α_c (0 for deep groove)"
    )
    diametral_clearance_m: float = Field(
        default=0.0, ge=0.0, description="P_d; when > 0 with α_c = 0 it sets α_c by Eq. 4.2"
    )
    youngs_modulus_Pa: float = Field(default=208e9, gt=0.0, description="rings (and balls)")
    poisson_ratio: float = Field(default=0.3, gt=-1.0, lt=0.5)
    ball_youngs_modulus_Pa: float | None = Field(default=None, gt=0.0)
    ball_poisson_ratio: float | None = Field(default=None, gt=-1.0, lt=0.5)
    bearing_type: Literal["angular_contact", "deep_groove"] = "angular_contact"
    load_distribution: Literal["classical", "end_ball"] = Field(
        default="classical",
        description="ε of Eq. 4.9 (classical) or δ_max/(δ_max−δ(π)) (end_ball); ASSUMPTION",
    )
    dynamic_load_rating_N: float | None = Field(default=None, gt=0.0, description="catalogue C")
    static_load_rating_N: float | None = Field(default=None, gt=0.0, description="catalogue C0")
    lubrication: Literal["grease", "oil_mist", "oil_bath", "vertical_oil_jet"] = (
        "vertical_oil_jet"
    )
    palmgren_f0: float | None = Field(default=None, ge=0.0, description="overrides the table")
    viscosity_mm2_s: float = Field(default=100.0, gt=0.0, description="ν for M0 (customary)")
    palmgren_z: float | None = Field(default=None, ge=0.0)
    palmgren_y: float | None = Field(default=None, ge=0.0)
    static_radial_factor: float | None = Field(default=None, ge=0.0, description="ISO 76 X0")
    static_axial_factor: float | None = Field(default=None, ge=0.0, description="ISO 76 Y0")
    validity_pressure_Pa: float = Field(
        default=4.2e9, gt=0.0, description="Hertz pressure that ends the model's range (ISO 76)"
    )

    @model_validator(mode="after")
    def _check_geometry(self) -> BallBearing:
        if self.pitch_diameter_m <= self.ball_diameter_m:
            raise ValueError(
                f"pitch_diameter_m ({self.pitch_diameter_m}) must exceed ball_diameter_m "
                f"({self.ball_diameter_m})"
            )
        if self.diametral_clearance_m > 0.0:
            c = 1.0 - self.diametral_clearance_m / (2.0 * self.total_curvature_m)
            if c <= 0.0:
                raise ValueError(
                    "diametral_clearance_m is larger than 2 S_G: no contact angle exists "
                    f"(allowed: 0 <= P_d < {2 * self.total_curvature_m:.3e} m)"
                )
            if self.contact_angle_rad > 0.0 and abs(np.arccos(c) - self.contact_angle_rad) > 1e-6:
                raise ValueError(
                    "contact_angle_rad and diametral_clearance_m disagree (Eq. 4.2 gives "
                    f"{np.arccos(c):.6f} rad); give one of them, or both consistent"
                )
        return self

    # ---- geometry -------------------------------------------------------------------------
    @property
    def total_curvature_m(self) -> float:
        """S_G = (f_i + f_o − 1) D (model.md Eq. 4.1; Harris's A = B D)."""
        return (self.inner_conformity + self.outer_conformity - 1.0) * self.ball_diameter_m

    @property
    def free_contact_angle_rad(self) -> float:
        """α_c, from the clearance when only the clearance is given (Eq. 4.2)."""
        if self.diametral_clearance_m > 0.0 and self.contact_angle_rad == 0.0:
            return float(
                np.arccos(1.0 - self.diametral_clearance_m / (2.0 * self.total_curvature_m))
            )
        return self.contact_angle_rad

    @property
    def eta_per_Pa(self) -> float:
        E_b = self.ball_youngs_modulus_Pa or self.youngs_modulus_Pa
        nu_b = self.ball_poisson_ratio if self.ball_poisson_ratio is not None else self.poisson_ratio
        return hertz.elastic_parameter(self.youngs_modulus_Pa, self.poisson_ratio, E_b, nu_b)

    @cached_property
    def inner_contact(self) -> hertz.ContactConstants:
        return hertz.contact_constants(
            self.ball_diameter_m, self.pitch_diameter_m, self.inner_conformity,
            self.free_contact_angle_rad, "inner", self.eta_per_Pa,
        )

    @cached_property
    def outer_contact(self) -> hertz.ContactConstants:
        return hertz.contact_constants(
            self.ball_diameter_m, self.pitch_diameter_m, self.outer_conformity,
            self.free_contact_angle_rad, "outer", self.eta_per_Pa,
        )

    @property
    def load_deflection_constant(self) -> float:
        """K_n, N/m^1.5, computed once at α_c (model.md §4.2 ASSUMPTION)."""
        return hertz.series_constant(
            self.inner_contact.load_deflection_constant, self.outer_contact.load_deflection_constant
        )

    # ---- ratings and validity -------------------------------------------------------------
    def iso_dynamic_load_rating(self) -> float:
        return dynamic_load_rating_iso281(
            self.ball_diameter_m, self.n_balls, self.pitch_diameter_m, self.free_contact_angle_rad
        )

    def iso_static_load_rating(self) -> float:
        return static_load_rating_iso76(
            self.ball_diameter_m, self.n_balls, self.pitch_diameter_m, self.free_contact_angle_rad
        )

    def max_contact_pressure(self, ball_load_N: float) -> float:
        """Largest Hertz pressure (inner or outer contact) under one ball load, Pa."""
        return max(
            hertz.max_contact_pressure(
                ball_load_N, c.curvature_sum_per_m, c.ellipticity, c.elliptic_E, self.eta_per_Pa
            )
            for c in (self.inner_contact, self.outer_contact)
        )

    def race_pressures(self, ball_load_N):
        """(inner, outer) Hertz pressure p_max = 3Q/(2π a b) under ball load(s) Q, Pa (scalar or
        array): p ∝ Q^(1/3), so each race's coefficient is its pressure under 1 N."""
        q = np.maximum(np.asarray(ball_load_N, dtype=float), 0.0)
        return tuple(
            hertz.max_contact_pressure(
                1.0, c.curvature_sum_per_m, c.ellipticity, c.elliptic_E, self.eta_per_Pa)
            * np.cbrt(q) for c in (self.inner_contact, self.outer_contact))

    @property
    def validity_ball_load_N(self) -> float:
        """Ball load at which the Hertz pressure reaches ``validity_pressure_Pa`` (min of races)."""
        return min(
            hertz.load_at_pressure(
                self.validity_pressure_Pa, c.curvature_sum_per_m, c.ellipticity, c.elliptic_E,
                self.eta_per_Pa,
            )
            for c in (self.inner_contact, self.outer_contact)
        )

    # ---- kernel block ---------------------------------------------------------------------
    @cached_property
    def kernel_params(self) -> np.ndarray:
        """The row's flat float64 block for the compiled kernels (layout in :mod:`.layout`)."""
        p = np.zeros(ROW_SIZE)
        p[R_SG] = self.total_curvature_m
        p[R_ALPHA0] = self.free_contact_angle_rad
        p[R_KN] = self.load_deflection_constant
        p[R_Z] = float(self.n_balls)
        p[R_EPS_MODE] = 0.0 if self.load_distribution == "classical" else 1.0
        p[R_DM] = self.pitch_diameter_m
        p[R_F0] = (
            self.palmgren_f0
            if self.palmgren_f0 is not None
            else PALMGREN_F0[self.bearing_type][self.lubrication]
        )
        p[R_NU] = self.viscosity_mm2_s
        z, y = PALMGREN_ZY[self.bearing_type]
        p[R_FZ] = self.palmgren_z if self.palmgren_z is not None else z
        p[R_FY] = self.palmgren_y if self.palmgren_y is not None else y
        p[R_C0] = self.static_load_rating
        x0, y0 = ISO76_X0Y0[self.bearing_type]
        p[R_X0] = self.static_radial_factor if self.static_radial_factor is not None else x0
        p[R_Y0] = self.static_axial_factor if self.static_axial_factor is not None else y0
        p[R_P1_MODE] = 0.0 if self.bearing_type == "angular_contact" else 1.0
        p[R_Q_LIMIT] = self.validity_ball_load_N
        p[R_SG_LIMIT] = self.total_curvature_m
        p[R_AR0], p[R_AA0] = _loads().free_groove_offsets(p[R_SG], p[R_ALPHA0])
        p.flags.writeable = False
        return p

    # ---- forces ---------------------------------------------------------------------------
    def loaded_contact_angle(self, delta_r_m: float, delta_a_m: float) -> float:
        """α'_c of the most loaded ball (model.md Eq. 4.7), rad."""
        return float(
            _loads().loaded_contact_angle(
                max(delta_r_m, 0.0), delta_a_m, self.total_curvature_m, self.free_contact_angle_rad
            )
        )

    def max_ball_deflection(self, delta_r_m: float, delta_a_m: float) -> float:
        return float(
            _loads().max_ball_deflection(
                max(delta_r_m, 0.0), delta_a_m, self.total_curvature_m, self.free_contact_angle_rad
            )
        )

    def forces(
        self, delta_r_m: float | np.ndarray, delta_a_m: float | np.ndarray, method: Method = "sjovall"
    ) -> tuple[float, float] | tuple[np.ndarray, np.ndarray]:
        """(F_r, F_a) in N for radial and axial deflections in m (scalars or arrays)."""
        m = _METHOD[method]
        if np.ndim(delta_r_m) == 0 and np.ndim(delta_a_m) == 0:
            fr, fa, _ = _loads().row_forces(float(delta_r_m), float(delta_a_m), self.kernel_params,
                                            0, m)
            return float(fr), float(fa)
        dr, da = np.broadcast_arrays(np.asarray(delta_r_m, float), np.asarray(delta_a_m, float))
        fr, fa, _ = _loads().row_forces_array(
            dr.ravel().copy(), da.ravel().copy(), self.kernel_params, 0, m, False
        )
        return fr.reshape(dr.shape), fa.reshape(dr.shape)

    def max_ball_load(self, delta_r_m: float, delta_a_m: float) -> float:
        """Q_max, N (Sjövall procedure)."""
        return float(_loads().row_forces(float(delta_r_m), float(delta_a_m), self.kernel_params,
                                         0, 0)[2])

    def deflections(self, Fr_N: float, Fa_N: float) -> tuple[float, float]:
        """(δ_r, δ_a) that carry (F_r, F_a): the forward, load-given problem (Newton).

        A single angular-contact row cannot carry a radial load without its induced thrust:
        loads outside the feasible set raise ``ValueError``.
        """
        return _solve_deflections(self.forces, Fr_N, Fa_N, self._deflection_guess)

    def _deflection_guess(self, Fr: float, Fa: float) -> tuple[float, float]:
        Kn, Z, a0 = self.load_deflection_constant, self.n_balls, self.free_contact_angle_rad
        dr = (Fr / (Z * Kn * 0.2288 * max(np.cos(a0), 0.1))) ** (2.0 / 3.0) if Fr > 0 else 0.0
        da = 0.0
        if Fa > 0:
            alpha = self.thrust_contact_angle(Fa)
            da = self.total_curvature_m * np.sin(alpha - a0) / np.cos(alpha)
        return dr, da

    def thrust_contact_angle(self, Fa_N: float) -> float:
        """Loaded contact angle under a pure thrust load: Jones (1946) / Harris, Eq. (4.8).

        F_a / (Z K_n S_G^1.5) = sin α (cos α_c / cos α − 1)^1.5, solved for α > α_c.
        """
        _finite("Fa_N", Fa_N)
        if Fa_N <= 0.0:
            return self.free_contact_angle_rad
        a0 = self.free_contact_angle_rad
        target = Fa_N / (self.n_balls * self.load_deflection_constant * self.total_curvature_m**1.5)

        def f(alpha: float) -> float:
            return np.sin(alpha) * max(np.cos(a0) / np.cos(alpha) - 1.0, 0.0) ** 1.5 - target

        hi = np.pi / 2 - 1e-9
        if f(hi) < 0.0:
            raise ValueError(f"Fa_N = {Fa_N} N exceeds what the row can carry in this model")
        from scipy.optimize import brentq

        return float(brentq(f, a0, hi, xtol=1e-15, rtol=1e-15, maxiter=500))

    def friction_torque(self, speed_rad_s: float, Fr_N: float, Fa_N: float) -> float:
        """Palmgren T = M0 + M1 of the row in N m, before the factor c_Tf (model.md §7.1)."""
        return float(_torque().row_friction_torque_Nm(speed_rad_s, Fr_N, Fa_N,
                                                      self.kernel_params, 0))


class BearingPair:
    """Duplex back-to-back (DB) pair of two identical rows sharing δ_r (model.md §4.7).

    ``forces`` returns the radial force of both rows and the signed net axial force
    F_aA − F_aB, which is zero at δ_a = 0 (the induced thrusts cancel).
    """

    def __init__(
        self,
        row: BallBearing,
        *,
        dynamic_load_rating_N: float | None = None,
        static_load_rating_N: float | None = None,
    ) -> None:
        if not isinstance(row, BallBearing):
            raise TypeError("row must be a BallBearing")
        for name, v in (
            ("dynamic_load_rating_N", dynamic_load_rating_N),
            ("static_load_rating_N", static_load_rating_N),
        ):
            if v is not None and not (np.isfinite(v) and v > 0):
                raise ValueError(f"{name} must be a finite number > 0, got {v!r}")
        self.row = row
        self._C = dynamic_load_rating_N
        self._C0 = static_load_rating_N

    def __repr__(self) -> str:
        return f"BearingPair({self.row!r})"

    @property
    def load_deflection_constant(self) -> float:
        return self.row.load_deflection_constant

    @property
    def kernel_params(self) -> np.ndarray:
        return self.row.kernel_params

    @property
    def dynamic_load_rating(self) -> float:
        """The pair's dynamic load rating C, the catalogue value or else 2^0.7 C_row (ISO 281,
        i = 2)."""
        if self._C is not None:
            return self._C
        if self.row.dynamic_load_rating_N is not None:
            return 2.0**0.7 * self.row.dynamic_load_rating_N
        r = self.row
        return dynamic_load_rating_iso281(
            r.ball_diameter_m, r.n_balls, r.pitch_diameter_m, r.free_contact_angle_rad, n_rows=2
        )

    @property
    def static_load_rating(self) -> float:
        """C0 of the pair: catalogue value, else 2 C0_row (ISO 76, i = 2)."""
        if self._C0 is not None:
            return self._C0
        return 2.0 * self.row.static_load_rating

    @property
    def dynamic_load_rating_is_estimate(self) -> bool:
        return self._C is None and self.row.dynamic_load_rating_N is None

    @property
    def static_load_rating_is_estimate(self) -> bool:
        return self._C0 is None and self.row.static_load_rating_N is None

    def loaded_contact_angle(self, delta_r_m: float, delta_a_m: float) -> float:
        """α'_c of the axially loaded row (row A for δ_a ≥ 0)."""
        return self.row.loaded_contact_angle(delta_r_m, abs(delta_a_m))

    def forces(
        self, delta_r_m: float | np.ndarray, delta_a_m: float | np.ndarray, method: Method = "sjovall"
    ) -> tuple[float, float] | tuple[np.ndarray, np.ndarray]:
        m = _METHOD[method]
        p = self.row.kernel_params
        if np.ndim(delta_r_m) == 0 and np.ndim(delta_a_m) == 0:
            fn, fz, *_ = _loads().pair_forces(float(delta_r_m), float(delta_a_m), p, 0, m)
            return float(fn), float(fz)
        dr, da = np.broadcast_arrays(np.asarray(delta_r_m, float), np.asarray(delta_a_m, float))
        fn, fz, _ = _loads().row_forces_array(dr.ravel().copy(), da.ravel().copy(), p, 0, m, True)
        return fn.reshape(dr.shape), fz.reshape(dr.shape)

    def row_loads(self, delta_r_m: float, delta_a_m: float) -> tuple[float, float, float, float]:
        """(F_rA, F_aA, F_rB, F_aB): each row's own loads, for the per-row Palmgren torque."""
        _, _, frA, faA, frB, faB, _ = _loads().pair_forces(
            float(delta_r_m), float(delta_a_m), self.row.kernel_params, 0, 0
        )
        return frA, faA, frB, faB

    def max_ball_load(self, delta_r_m: float, delta_a_m: float) -> float:
        return max(self.row.max_ball_load(delta_r_m, delta_a_m),
                   self.row.max_ball_load(delta_r_m, -delta_a_m))

    def deflections(self, Fr_N: float, Fa_N: float) -> tuple[float, float]:
        return _solve_deflections(self.forces, Fr_N, Fa_N, self._deflection_guess)

    def _deflection_guess(self, Fr: float, Fa: float) -> tuple[float, float]:
        dr, _ = self.row._deflection_guess(0.5 * Fr, 0.0)
        _, da = self.row._deflection_guess(0.0, abs(Fa))
        return dr, float(np.sign(Fa) * da)

    def friction_torque(self, speed_rad_s: float, Fr_N: float, Fa_N: float) -> float:
        """T_pair = T_A + T_B with each row's own loads (model.md §7.1), N m, before c_Tf."""
        dr, da = self.deflections(Fr_N, Fa_N)
        frA, faA, frB, faB = self.row_loads(dr, da)
        return self.row.friction_torque(speed_rad_s, frA, faA) + self.row.friction_torque(
            speed_rad_s, frB, faB
        )


def _solve_deflections(forces, Fr: float, Fa: float, guess) -> tuple[float, float]:
    """Newton on (δ_r, δ_a) with a finite-difference Jacobian and step halving."""
    _finite("Fr_N", Fr)
    _finite("Fa_N", Fa)
    if Fr < 0.0:
        raise ValueError(f"Fr_N must be >= 0, got {Fr!r}")
    if Fr == 0.0 and Fa == 0.0:
        return 0.0, 0.0
    x = np.array(guess(Fr, Fa), dtype=float)
    scale = max(abs(Fr), abs(Fa))
    target = np.array([Fr, Fa])
    radial_free = Fr == 0.0

    def resid(v: np.ndarray) -> np.ndarray:
        fr, fa = forces(max(v[0], 0.0), v[1])
        return (np.array([fr, fa]) - target) / scale

    if radial_free:
        x[0] = 0.0
    r = resid(x)
    for _ in range(200):
        if np.max(np.abs(r)) < 1e-13:
            break
        L = max(abs(x[0]), abs(x[1]), 1e-9)
        h = 1e-7 * L
        J = np.empty((2, 2))
        for j in range(2):
            xp = x.copy()
            xp[j] += h
            xm = x.copy()
            xm[j] -= h
            if j == 0 and xm[0] < 0.0:
                xm[0] = x[0]
                J[:, j] = (resid(xp) - r) / (xp[0] - x[0])
            else:
                J[:, j] = (resid(xp) - resid(xm)) / (2 * h)
        if radial_free:
            if J[1, 1] == 0.0:
                break
            dx = np.array([0.0, -r[1] / J[1, 1]])
        else:
            try:
                dx = np.linalg.solve(J, -r)
            except np.linalg.LinAlgError:
                break
        step = 1.0
        norm0 = np.max(np.abs(r))
        while step > 1e-6:
            xn = x + step * dx
            if xn[0] < 0.0:
                xn[0] = 0.5 * x[0]
            rn = resid(xn)
            if np.max(np.abs(rn)) < norm0:
                break
            step *= 0.5
        else:
            break
        x, r = xn, rn
    if np.max(np.abs(r)) > 1e-10:
        raise ValueError(
            f"no deflection carries Fr_N = {Fr}, Fa_N = {Fa} in this bearing model "
            "(a single angular-contact row needs Fa of at least about 1.2 Fr tan(alpha))"
        )
    return float(max(x[0], 0.0)), float(x[1])
