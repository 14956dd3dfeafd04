"""Validated case configuration (pydantic v2): SI floats, unit-suffixed names, frozen.

A case is a tree of small models; every field carries its unit in its name and its allowed
range in its constraints, so a bad value fails before any compute starts with a message that
names the dotted key. Choices the paper leaves open (model.md ASSUMPTIONs) are settings here.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from .bearing import BallBearing, BearingPair

SCHEMA_VERSION = 1


class _Section(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    @field_validator("*", mode="before")
    @classmethod
    def _no_booleans_as_numbers(cls, value: Any, info: ValidationInfo) -> Any:
        """pydantic would take true as 1 for a number, and 1 or "yes" for a boolean; here a
        boolean is only ever a boolean (true/false) and a number never one."""
        ann = cls.model_fields[info.field_name].annotation
        takes_bool = ann is bool or bool in getattr(ann, "__args__", ())
        if isinstance(value, bool) and not takes_bool:
            raise ValueError(f"must be a number, not the boolean {str(value).lower()}")
        if takes_bool and value is not None and not isinstance(value, bool):
            raise ValueError("must be true or false")
        return value


class RotorConfig(_Section):
    """Rigid vertical rotor (model.md §1-§2)."""

    mass_kg: float = Field(gt=0.0, description="rotor mass m")
    polar_inertia_kg_m2: float = Field(gt=0.0, description="polar moment of inertia J_p")
    transverse_inertia_kg_m2: float = Field(
        gt=0.0, description="transverse moment of inertia J_d about the centre of mass"
    )
    bearing_distance_m: float = Field(
        gt=0.0, description="distance l from the centre of mass up to the auxiliary-bearing plane"
    )
    journal_diameter_m: float = Field(gt=0.0, description="rotor (sleeve) diameter d_R at the AB")
    unbalance_kg_m: float = Field(ge=0.0, description="AB-plane equivalent unbalance U (Eq. 2.9)")
    unbalance_phase_rad: float = Field(default=0.0, description="angle of U at θ = 0")
    # Model B (the free rotor, model.md Eq. 2.3):
    lower_bearing_distance_m: float | None = Field(
        default=None, gt=0.0, description="model B: distance l_l from the centre of mass down to "
        "the lower AB plane (needed when the lower AB is on)",
    )
    static_unbalance_kg_m: float = Field(
        default=0.0, ge=0.0, description="model B: static unbalance m e at the centre of mass"
    )
    static_unbalance_phase_rad: float = 0.0
    couple_unbalance_kg_m2: float | None = Field(
        default=None, ge=0.0, description="model B: couple unbalance (J_d − J_p) τ; None: U l, "
        "the moment of model A's AB-plane unbalance",
    )
    couple_unbalance_phase_rad: float | None = Field(
        default=None, description="model B: phase of the couple unbalance; None: unbalance_phase_rad"
    )
    center_of_mass_fixed: bool = Field(
        default=False, description="model B: hold the centre of mass laterally (a constraint, "
        "which makes model B's upper AB obey model A)",
    )

    @property
    def couple_unbalance(self) -> float:
        if self.couple_unbalance_kg_m2 is not None:
            return self.couple_unbalance_kg_m2
        return self.unbalance_kg_m * self.bearing_distance_m

    @property
    def couple_phase(self) -> float:
        p = self.couple_unbalance_phase_rad
        return self.unbalance_phase_rad if p is None else p


class AuxiliaryBearingConfig(_Section):
    """The auxiliary (touchdown) bearing and its ring friction (model.md §4, §7)."""

    arrangement: Literal["duplex_db", "single"] = Field(
        default="duplex_db", description="back-to-back pair (model.md §4.7) or one row"
    )
    row: BallBearing
    friction_torque_coefficient: float = Field(
        ge=0.0, description="c_Tf: actual ring torque T_IE = c_Tf · T (Palmgren)"
    )
    ring_inertia_kg_m2: float = Field(
        gt=0.0, description="effective inner-ring inertia J_IR incl. balls and cage (Eq. 2.7)"
    )
    breakaway_torque_factor: float = Field(
        default=1.0, ge=1.0, description="starting torque / running torque at n = 0 (§7.3)"
    )
    dynamic_load_rating_N: float | None = Field(
        default=None, gt=0.0, description="catalogue C of the assembly; else ISO 281 estimate"
    )
    static_load_rating_N: float | None = Field(
        default=None, gt=0.0, description="catalogue C0 of the assembly; else ISO 76 estimate"
    )

    def bearing(self) -> BallBearing | BearingPair:
        if self.arrangement == "duplex_db":
            return BearingPair(
                self.row,
                dynamic_load_rating_N=self.dynamic_load_rating_N,
                static_load_rating_N=self.static_load_rating_N,
            )
        return self.row

    @property
    def rated_dynamic_load_N(self) -> float:
        if self.arrangement == "single" and self.dynamic_load_rating_N is not None:
            return self.dynamic_load_rating_N
        return self.bearing().dynamic_load_rating

    @property
    def rated_static_load_N(self) -> float:
        if self.arrangement == "single" and self.static_load_rating_N is not None:
            return self.static_load_rating_N
        return self.bearing().static_load_rating

    @property
    def rated_dynamic_load_is_estimate(self) -> bool:
        """True when C is the ISO 281 estimate, False when it is a catalogue value."""
        if self.arrangement == "single" and self.dynamic_load_rating_N is not None:
            return False
        return self.bearing().dynamic_load_rating_is_estimate

    @property
    def rated_static_load_is_estimate(self) -> bool:
        """True when C0 is the ISO 76 estimate, False when it is a catalogue value."""
        if self.arrangement == "single" and self.static_load_rating_N is not None:
            return False
        return self.bearing().static_load_rating_is_estimate


class GeometryConfig(_Section):
    """Gaps between rotor and inner ring (model.md §3)."""

    radial_clearance_m: float = Field(gt=0.0, description="radial gap c = (d_i − d_R)/2")
    axial_gap_m: float = Field(gt=0.0, description="axial gap g_a to the inner-ring end face")
    face_radius_m: float | None = Field(
        default=None, gt=0.0, description="mean radius R_e of the end-face annulus; None: d_i/2"
    )
    axial_bearing: Literal["upper", "lower"] = Field(
        default="upper", description="model B: the AB whose end face carries the rotor's weight"
    )


class FrictionConfig(_Section):
    """Rotor-inner-ring Coulomb friction (model.md §6)."""

    coefficient: float = Field(ge=0.0, description="kinetic coefficient μ")
    static_coefficient: float | None = Field(
        default=None, ge=0.0, description="μ_s ≥ μ; None means μ_s = μ (the paper's single μ)"
    )
    end_face: Literal["torque", "lateral"] = Field(
        default="torque",
        description="end-face friction as a pure torque with slip R_e(Ω − β̇) (default), or the "
        "literal reading: a lateral force opposite Δv added to the cylinder friction (§6.4)",
    )
    axial: Literal["separate", "literal"] = Field(
        default="separate",
        description="axial cylinder friction only without end-face contact (default) or always",
    )

    @model_validator(mode="after")
    def _static_not_below_kinetic(self) -> FrictionConfig:
        if self.static_coefficient is not None and self.static_coefficient < self.coefficient:
            raise ValueError(
                f"static_coefficient ({self.static_coefficient}) must be >= coefficient "
                f"({self.coefficient})"
            )
        return self

    @property
    def mu_s(self) -> float:
        return self.coefficient if self.static_coefficient is None else self.static_coefficient


class DampingConfig(_Section):
    """Contact damping c = c_d · k_lin (Sopanen & Mikkola 2003; model.md §5)."""

    coefficient_s: float = Field(ge=0.0, description="damping factor c_d")


class LowerBearingConfig(_Section):
    """Model B's lower auxiliary bearing; unset values repeat the upper AB's."""

    enabled: bool = Field(default=False, description="the paper's simplification: no lower AB")
    auxiliary_bearing: AuxiliaryBearingConfig | None = Field(
        default=None, description="bearing, c_Tf and ring inertia; None: as the upper AB"
    )
    radial_clearance_m: float | None = Field(default=None, gt=0.0)
    friction_coefficient: float | None = Field(default=None, ge=0.0)
    static_friction_coefficient: float | None = Field(default=None, ge=0.0)
    damping_coefficient_s: float | None = Field(default=None, ge=0.0)


class InitialStateConfig(_Section):
    """State at the drop (model.md §1.2: all zero except the spin)."""

    spin_speed_rad_s: float = Field(gt=0.0, description="Ω(0)")
    spin_angle_rad: float = 0.0
    x_m: float = 0.0
    y_m: float = 0.0
    z_m: float = 0.0
    vx_m_s: float = 0.0
    vy_m_s: float = 0.0
    vz_m_s: float = 0.0
    inner_ring_speed_rad_s: float = 0.0
    # Model B: an initial tilt and tilt rate (conical motion at the drop).
    tilt_x_rad: float = 0.0
    tilt_y_rad: float = 0.0
    tilt_rate_x_rad_s: float = 0.0
    tilt_rate_y_rad_s: float = 0.0
    allow_initial_contact: bool = Field(
        default=False, description="start with the rotor inside an AB (penetrating it); refused "
        "unless set, because the elastic force it starts with is of the input's making",
    )


class SolverConfig(_Section):
    """Dormand-Prince 5(4) settings (model.md §8)."""

    rtol: float = Field(default=1e-6, gt=1e-13, lt=1e-1)
    atol_position_m: float = Field(default=1e-10, gt=0.0)
    atol_velocity_m_s: float = Field(default=1e-7, gt=0.0)
    atol_angle_rad: float = Field(default=1e-7, gt=0.0)
    atol_speed_rad_s: float = Field(default=1e-5, gt=0.0)
    first_step_s: float = Field(default=1e-6, gt=0.0)
    max_step_free_s: float = Field(default=1e-4, gt=0.0, description="max step without contact")
    max_step_contact_s: float = Field(default=1e-4, gt=0.0, description="max step in contact")
    contact_period_fraction: float = Field(
        default=0.1, gt=0.0, le=1.0, description="max step in contact / 2π√(M_e/k_lin)"
    )
    min_step_s: float = Field(default=1e-14, gt=0.0)
    max_steps: int = Field(default=20_000_000, ge=1)
    output_rate_hz: float = Field(default=10_000.0, gt=0.0)
    stick_hysteresis: float = Field(
        default=0.01, ge=0.0, lt=1.0, description="stick is left when the bound is exceeded by this"
    )
    stick_velocity_m_s: float = Field(
        default=1e-3, gt=0.0, description="|Δv| below which a contact may start in stick"
    )
    baumgarte_time_s: float = Field(
        default=1e-3, gt=0.0, description="τ_B of the stick drift correction (§6.2)"
    )
    segments: int = Field(default=100, ge=1, le=100_000, description="progress-bar segments")
    contact_log: bool = Field(
        default=True, description="write the contact log (every contact's onset, end and peaks) "
        "beside the resampled series")
    output_in_memory_mb: float = Field(
        default=256.0, ge=0.0, description="planned output size above which the samples go to a "
        "file as the run goes (memory then stays bounded whatever the end time)")


class StopConfig(_Section):
    """When a run ends (model.md §9; the paper: 0.5 s if backward whirl, else 20 s)."""

    t_end_s: float = Field(default=20.0, gt=0.0)
    stop_on_backward_whirl: bool = True
    whirl_check_time_s: float = Field(default=0.5, gt=0.0)
    whirl_check_window_s: float = Field(default=0.05, gt=0.0)
    backward_whirl_rule: Literal["backward", "dry_whip"] = Field(
        default="backward",
        description="which whirl stops the run at the check time: 'backward' (the paper's: any "
        "negative mean whirl speed, backward rub or dry whip) or 'dry_whip' (only a ring that "
        "has stopped or |α̇| > 2Ω)",
    )
    ring_stopped_fraction: float = Field(
        default=0.05, gt=0.0, lt=1.0, description="β̇ counts as stopped below this × Ω(0)"
    )
    stop_out_of_validity: bool = False
    max_normal_force_N: float | None = Field(
        default=None, gt=0.0, description="stop once F_n exceeds this (cheap sweeps)"
    )


class AnalysisConfig(_Section):
    """Post-processing definitions (model.md §9; the quantitative details are ASSUMPTIONs)."""

    force_windows_s: tuple[tuple[float, float], ...] = Field(
        default=((0.0, 0.5), (0.5, 5.0), (5.0, 20.0)),
        description="[start, end) windows of the maximum-force metrics (the paper's three)",
    )
    whirl_filter_s: float | None = Field(
        default=None, gt=0.0, description="moving-average length of the whirl speed; None: one "
        "spin period 2π/Ω(0)",
    )
    final_window_s: float = Field(
        default=0.05, gt=0.0, description="end window for the final whirl direction, steady "
        "whirl speed, final deflection and steady axial position",
    )
    transition_tolerance: float = Field(
        default=0.02, gt=0.0, lt=1.0, description="T_t: fluctuation below this × steady value"
    )
    transition_horizon_s: float = Field(
        default=1.0, gt=0.0, description="T_t: the whirl must stay within the tolerance of its "
        "steady value (the mean over the last final_window_s of this horizon) for this long",
    )
    transition_window_s: float = Field(
        default=0.1, gt=0.0, description="window of the sliding-window T_t variant"
    )
    early_window_s: float = Field(
        default=0.05, gt=0.0, description="the first rub-impacts: contacts and force in [0, this)"
    )
    force_threshold_N: float = Field(
        default=800e3, gt=0.0, description="report when F_n first exceeds this (the paper's "
        "800 kN at c_Tf = 2)",
    )

    @model_validator(mode="after")
    def _check_windows(self) -> AnalysisConfig:
        for i, (a, b) in enumerate(self.force_windows_s):
            if not (0.0 <= a < b):
                raise ValueError(f"force_windows_s[{i}] = [{a}, {b}]: need 0 <= start < end")
        return self


class Config(_Section):
    """A complete touchdown case."""

    schema_version: int = SCHEMA_VERSION
    parameter_set: str = Field(default="custom", description="name of the preset it came from")
    name: str | None = Field(
        default=None, max_length=200, description="the case's name in titles and reports; None: "
        "the case file's name, else the parameter set")
    model: Literal["A", "B"] = Field(
        default="A", description="A (registry name rigid_3dof): 3-DOF rotor tilting about G (the "
        "paper); B (rigid_5dof): the free 5-DOF rotor with upper and lower ABs",
    )

    @field_validator("model", mode="before")
    @classmethod
    def _registry_name(cls, v):
        # The registry names of rotordrop.models are accepted and stored as the paper's letters,
        # so that a case's hash does not depend on which name it was given by.
        return {"rigid_3dof": "A", "rigid_5dof": "B"}.get(v, v)
    gravity_m_s2: float = Field(default=9.81, ge=0.0)
    rotor: RotorConfig
    auxiliary_bearing: AuxiliaryBearingConfig
    geometry: GeometryConfig
    friction: FrictionConfig
    damping: DampingConfig
    lower_bearing: LowerBearingConfig = LowerBearingConfig()
    initial_state: InitialStateConfig
    solver: SolverConfig = SolverConfig()
    stop: StopConfig = StopConfig()
    analysis: AnalysisConfig = AnalysisConfig()

    @model_validator(mode="after")
    def _check_consistency(self) -> Config:
        if self.schema_version != SCHEMA_VERSION:
            raise ValueError(f"schema_version must be {SCHEMA_VERSION}, got {self.schema_version}")
        if self.stop.stop_on_backward_whirl and self.stop.whirl_check_window_s > (
            self.stop.whirl_check_time_s
        ):
            raise ValueError("stop.whirl_check_window_s must not exceed stop.whirl_check_time_s")
        lb = self.lower_bearing
        if self.model == "A":
            if lb.enabled:
                raise ValueError("lower_bearing.enabled needs model = 'B' (model A has one AB)")
            if self.geometry.axial_bearing != "upper":
                raise ValueError("geometry.axial_bearing = 'lower' needs model = 'B'")
            s = self.initial_state
            if any((s.tilt_x_rad, s.tilt_y_rad, s.tilt_rate_x_rad_s, s.tilt_rate_y_rad_s)):
                raise ValueError("initial_state.tilt_* need model = 'B' (model A's state is the "
                                 "AB point: use x_m, y_m, vx_m_s, vy_m_s)")
        else:
            if self.friction.end_face != "torque":
                raise ValueError("friction.end_face: model B supports 'torque' only")
            if lb.enabled and self.rotor.lower_bearing_distance_m is None:
                raise ValueError("rotor.lower_bearing_distance_m is required when "
                                 "lower_bearing.enabled (allowed: > 0 m)")
            if self.geometry.axial_bearing == "lower" and not lb.enabled:
                raise ValueError("geometry.axial_bearing = 'lower' needs lower_bearing.enabled")
        return self

    # ---- derived ----------------------------------------------------------------------------
    @property
    def case_name(self) -> str:
        """What titles call this case: its ``name``, else its parameter set."""
        return self.name or self.parameter_set

    @property
    def inner_ring_bore_m(self) -> float:
        """d_i = d_R + 2c (model.md §3.1)."""
        return self.rotor.journal_diameter_m + 2.0 * self.geometry.radial_clearance_m

    @property
    def face_radius_m(self) -> float:
        r = self.geometry.face_radius_m
        return 0.5 * self.inner_ring_bore_m if r is None else r

    # ---- overrides --------------------------------------------------------------------------
    def with_overrides(self, overrides: dict[str, Any] | None = None, **kw: Any) -> Config:
        """A new validated config with dotted keys replaced, e.g. ``{"friction.coefficient": 0.2}``
        or ``{"geometry.radial_clearance_m": "0.2 mm"}`` (units converted as everywhere else).

        Raises ``ConfigError`` (a ``ValueError``) naming every bad key, value and what is
        allowed."""
        from pydantic import ValidationError

        from .casefile import ConfigError, apply_overrides, problems_from_validation

        data = self.model_dump(mode="python")
        if problems := apply_overrides(data, {**(overrides or {}), **kw}):
            raise ConfigError(problems)
        try:
            return Config.model_validate(data)
        except ValidationError as exc:
            raise ConfigError(problems_from_validation(exc)) from None

    def canonical_json(self) -> str:
        return json.dumps(self.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))


def flatten_dotted(data: dict[str, Any], prefix: str = ""):
    """(dotted key, value) of every leaf of a nested dict, depth first, in order."""
    for k, v in data.items():
        if isinstance(v, dict):
            yield from flatten_dotted(v, f"{prefix}{k}.")
        else:
            yield f"{prefix}{k}", v


def set_dotted(data: dict[str, Any], key: str, value: Any) -> None:
    """Set ``data[a][b][c] = value`` for key "a.b.c", refusing keys that do not exist."""
    parts = key.split(".")
    node: Any = data
    for i, part in enumerate(parts[:-1]):
        if not isinstance(node, dict) or part not in node:
            raise KeyError(f"unknown configuration key {'.'.join(parts[: i + 1])!r} (in {key!r})")
        node = node[part]
        if node is None:
            node = {}
    if not isinstance(node, dict) or parts[-1] not in node:
        raise KeyError(f"unknown configuration key {key!r}")
    node[parts[-1]] = value


@dataclass(frozen=True)
class Station:
    """One auxiliary-bearing station of a case, its settings resolved (unset ones of model B's
    lower AB repeat the upper AB's): what the packers, the metrics and the checks read."""

    index: int
    name: str
    bearing: AuxiliaryBearingConfig
    height_m: float  # signed distance of the AB plane above the centre of mass
    clearance_m: float
    mu: float
    mu_s: float
    c_d: float
    carries_axial: bool  # its inner ring's end face takes the rotor's weight


STATION_NAMES = ("upper", "lower")  # model A's one AB is the upper AB of the paper's rotor


def stations(cfg: Config) -> tuple[Station, ...]:
    """The case's auxiliary-bearing stations in order (the first carries today's bare keys)."""
    r = cfg.rotor
    upper = Station(0, STATION_NAMES[0], cfg.auxiliary_bearing, r.bearing_distance_m,
                    cfg.geometry.radial_clearance_m, cfg.friction.coefficient, cfg.friction.mu_s,
                    cfg.damping.coefficient_s, cfg.geometry.axial_bearing == "upper")
    if not (cfg.model == "B" and cfg.lower_bearing.enabled):
        return (upper,)
    lb = cfg.lower_bearing
    mu = cfg.friction.coefficient if lb.friction_coefficient is None else lb.friction_coefficient
    mu_s = lb.static_friction_coefficient
    if mu_s is None:
        mu_s = cfg.friction.mu_s if lb.friction_coefficient is None else mu
    cd = cfg.damping.coefficient_s if lb.damping_coefficient_s is None else lb.damping_coefficient_s
    lower = Station(1, STATION_NAMES[1], lb.auxiliary_bearing or cfg.auxiliary_bearing,
                    -(r.lower_bearing_distance_m or r.bearing_distance_m),
                    lb.radial_clearance_m or cfg.geometry.radial_clearance_m, mu, max(mu_s, mu),
                    cd, cfg.geometry.axial_bearing == "lower")
    return upper, lower
