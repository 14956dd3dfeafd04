"""Validated case configuration (pydantic v2), schema 2: SI floats, unit-suffixed names, frozen.

A case is the machine (its model, rotor and auxiliary-bearing stations: one class per model,
told apart by ``machine.model``), the state at the drop, and the solver, stop, analysis and
output settings. Every field carries its unit in its name and its allowed range in its
constraints, so a bad value fails before any compute starts with a message that names the
dotted key. Choices the paper leaves open (model.md ASSUMPTIONs) are settings here.

Schema-1 cases (one flat tree for both models) are read through :mod:`rotordrop.config_v1`.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from .bearing import BallBearing, BearingPair
from .bearing.bushing import PlainBushing
from .bearing.roller_bearing import CylindricalRollerBearing

SCHEMA_VERSION = 2
# The registry names of the models a case can name, and the paper's letters for them.
MODEL_ALIASES = {"A": "rigid_3dof", "B": "rigid_5dof"}
STATION_NAME_PATTERN = r"^[a-z][a-z0-9_]{0,31}$"
VERTICAL = (0.0, 0.0, -1.0)  # gravity down the spin axis: the paper's vertical rotor
DEFAULT_FORCE_WINDOWS = ((0.0, 0.5), (0.5, 5.0), (5.0, 20.0))  # the paper's three


def _strict_bool(cls: type[BaseModel], value: Any, info: ValidationInfo) -> Any:
    """pydantic would take true as 1 for a number, and 1 or "yes" for a boolean; here a boolean
    is only ever a boolean (true/false) and a number never one."""
    ann = cls.model_fields[info.field_name].annotation
    takes_bool = ann is bool or bool in getattr(ann, "__args__", ())
    if isinstance(value, bool) and not takes_bool:
        raise ValueError(f"must be a number, not the boolean {str(value).lower()}")
    if takes_bool and value is not None and not isinstance(value, bool):
        raise ValueError("must be true or false")
    return value


class _Frozen(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class _Section(_Frozen):
    _no_booleans_as_numbers = field_validator("*", mode="before")(classmethod(_strict_bool))


class RotorConfig(_Section):
    """Rigid rotor (model.md §1-§2): what both rigid models share."""

    mass_kg: float = Field(gt=0.0, description="rotor mass m")
    polar_inertia_kg_m2: float = Field(gt=0.0, description="polar moment of inertia J_p")
    transverse_inertia_kg_m2: float = Field(
        gt=0.0, description="transverse moment of inertia J_d about the centre of mass"
    )
    journal_diameter_m: float = Field(gt=0.0, description="rotor (sleeve) diameter d_R at the ABs")
    unbalance_kg_m: float = Field(
        ge=0.0, description="AB-plane equivalent unbalance U (Eq. 2.9); model rigid_5dof: its "
        "moment U h sets the couple unbalance when that is not given")
    unbalance_phase_rad: float = Field(default=0.0, description="angle of U at θ = 0")


class Rotor5DOFConfig(RotorConfig):
    """The free rigid rotor of model rigid_5dof (model.md Eq. 2.3)."""

    static_unbalance_kg_m: float = Field(
        default=0.0, ge=0.0, description="static unbalance m e at the centre of mass"
    )
    static_unbalance_phase_rad: float = 0.0
    couple_unbalance_kg_m2: float | None = Field(
        default=None, ge=0.0, description="couple unbalance (J_d − J_p) τ; None: U h of the "
        "first station, the moment of the AB-plane unbalance",
    )
    couple_unbalance_phase_rad: float | None = Field(
        default=None, description="phase of the couple unbalance; None: unbalance_phase_rad"
    )
    center_of_mass_fixed: bool = Field(
        default=False, description="hold the centre of mass laterally (a constraint, which makes "
        "the first station obey model rigid_3dof)",
    )

    @property
    def couple_phase(self) -> float:
        p = self.couple_unbalance_phase_rad
        return self.unbalance_phase_rad if p is None else p


class AuxiliaryBearingConfig(_Section):
    """The auxiliary (touchdown) bearing and its ring friction (model.md §4, §7)."""

    kind: Literal["ball", "cylindrical_roller", "bushing"] = Field(
        default="ball", description="ball: the rows of a ball bearing (row, arrangement); "
        "cylindrical_roller: a cylindrical roller bearing (roller; radial only, model.md §14); "
        "bushing: a plain bushing the sleeve rubs in (bushing; no ring, model.md §15)")
    arrangement: Literal["duplex_db", "single"] = Field(
        default="duplex_db", description="back-to-back pair (model.md §4.7) or one row"
    )
    row: BallBearing | None = Field(default=None, description="the ball row (kind = 'ball')")
    roller: CylindricalRollerBearing | None = Field(
        default=None, description="the roller bearing (kind = 'cylindrical_roller')")
    bushing: PlainBushing | None = Field(
        default=None, description="the plain bushing (kind = 'bushing')")
    friction_torque_coefficient: float | None = Field(
        default=None, ge=0.0, description="c_Tf: actual ring torque T_IE = c_Tf · T (Palmgren); "
        "a rolling bearing's, required (a bushing has no ring)"
    )
    ring_inertia_kg_m2: float | None = Field(
        default=None, gt=0.0, description="effective inner-ring inertia J_IR incl. balls and "
        "cage (Eq. 2.7); a rolling bearing's, required (a bushing has no ring)"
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

    @model_validator(mode="before")
    @classmethod
    def _one_roller_bearing(cls, data: Any) -> Any:
        # A roller bearing is one bearing: its arrangement, unless given, is 'single'.
        if isinstance(data, dict) and data.get("kind") in ("cylindrical_roller", "bushing") and (
                "arrangement" not in data):
            return {**data, "arrangement": "single"}
        return data

    @model_validator(mode="after")
    def _kind_has_its_bearing(self) -> AuxiliaryBearingConfig:
        own = {"ball": "row", "cylindrical_roller": "roller", "bushing": "bushing"}
        for kind, key in own.items():
            if kind != self.kind and getattr(self, key) is not None:
                raise ValueError(f"{key}: only with kind = {kind!r} (kind is {self.kind!r})")
        if self.kind == "bushing":
            if self.bushing is None:
                raise ValueError("bushing: kind = 'bushing' needs the bushing (length_m, "
                                 "bushing_youngs_modulus_Pa, hardness_Pa, wear_coefficient, …)")
            for key in ("friction_torque_coefficient", "ring_inertia_kg_m2",
                        "dynamic_load_rating_N", "static_load_rating_N"):
                if getattr(self, key) is not None:
                    raise ValueError(f"{key}: a bushing has no ring and no rolling elements "
                                     "(its ratings, if any, are bushing's own keys)")
            if self.arrangement != "single":
                raise ValueError(f"arrangement = {self.arrangement!r}: a bushing is one bore "
                                 "(allowed: 'single')")
            if self.breakaway_torque_factor != 1.0:
                raise ValueError("breakaway_torque_factor: a bushing has no ring torque")
            return self
        for key in ("friction_torque_coefficient", "ring_inertia_kg_m2"):
            if getattr(self, key) is None:
                raise ValueError(f"{key}: a {self.kind.replace('_', ' ')} bearing needs it "
                                 "(its inner ring's)")
        if self.kind == "ball":
            if self.row is None:
                raise ValueError("row: a ball bearing (kind = 'ball') needs its row (ball_"
                                 "diameter_m, n_balls, …)")
            if self.roller is not None:
                raise ValueError("roller: only with kind = 'cylindrical_roller' (kind is 'ball')")
        else:
            if self.roller is None:
                raise ValueError("roller: kind = 'cylindrical_roller' needs the roller bearing "
                                 "(roller_diameter_m, roller_length_m, n_rollers, …)")
            if self.row is not None:
                raise ValueError("row: only with kind = 'ball' (kind is 'cylindrical_roller')")
            if self.arrangement != "single":
                raise ValueError(f"arrangement = {self.arrangement!r}: a cylindrical roller "
                                 "bearing is one bearing (allowed: 'single')")
            if self.dynamic_load_rating_N is not None or self.static_load_rating_N is not None:
                raise ValueError("dynamic_load_rating_N / static_load_rating_N: give a roller "
                                 "bearing's catalogue ratings in roller (its own keys)")
        return self

    @property
    def kernel_params(self) -> Any:
        """The bearing's flat block of the compiled kernels (a ball row's, a pair's rows being
        two of it; or the roller bearing's)."""
        return self.bearing_of_kind.kernel_params

    @property
    def bearing_of_kind(self) -> Any:
        """The kind's own bearing: the ball row, the roller bearing or the bushing."""
        return {"ball": self.row, "cylindrical_roller": self.roller,
                "bushing": self.bushing}[self.kind]

    @property
    def ctf(self) -> float:
        """c_Tf in the kernels: 0 for a bushing, which has no ring torque."""
        c = self.friction_torque_coefficient
        return 0.0 if c is None else c

    @property
    def ring_inertia(self) -> float:
        """J_IR in the kernels: a bushing's ring (which never moves) is given 1 kg m²."""
        j = self.ring_inertia_kg_m2
        return 1.0 if j is None else j

    def bearing(self) -> BallBearing | BearingPair | CylindricalRollerBearing | PlainBushing:
        if self.kind in ("cylindrical_roller", "bushing"):
            return self.bearing_of_kind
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




class SupportConfig(_Section):
    """The mount of a station's bearing: its outer ring and housing as one mass on linear
    radial (and, at the station that carries the weight, axial) spring-dampers. Its
    displacement is measured from where it rests under its own weight, which its preload
    carries (so the weight itself does not enter)."""

    mass_kg: float = Field(gt=0.0, description="mass of the outer ring and housing that moves "
                           "on the support")
    radial_stiffness_N_per_m: float = Field(gt=0.0, description="linear radial stiffness k_s")
    radial_damping_N_s_per_m: float = Field(default=0.0, ge=0.0, description="linear radial "
                                        "damping c_s (acts across the gap too: a squeeze-film "
                                        "damper in its clearance)")
    radial_gap_m: float = Field(default=0.0, ge=0.0, description="radial play before the "
                                "spring engages (a tolerance ring, a squeeze-film damper's "
                                "clearance); 0: engaged from the start")
    cubic_stiffness_N_per_m3: float = Field(default=0.0, ge=0.0, description="cubic stiffness k_3 "
                                        "of an elastomer ring: F = k_s δ + k_3 δ³")
    axial_stiffness_N_per_m: float | None = Field(
        default=None, gt=0.0, description="axial stiffness of the housing; None: rigid "
        "axially. Only at the station whose end face carries the weight")
    axial_damping_N_s_per_m: float = Field(default=0.0, ge=0.0, description="axial damping of the "
                                       "housing (with axial_stiffness_N_per_m)")

    @model_validator(mode="after")
    def _axial_pair(self) -> SupportConfig:
        if self.axial_stiffness_N_per_m is None and self.axial_damping_N_s_per_m > 0.0:
            raise ValueError(f"axial_damping_N_s_per_m = {self.axial_damping_N_s_per_m}: needs "
                             "axial_stiffness_N_per_m (the housing is rigid axially without it)")
        return self


class ThermalConfig(_Section):
    """The station's lumped thermal network (model.md §12): five nodes (the rotor's sleeve, the
    inner ring, the balls, the outer ring, the housing) heated by the station's friction and
    contact damping, and their thermal growth fed back into the clearance and the bearing's
    preload. A value left unset is estimated from the geometry (model.md §12.3, docs list
    the formulas); set it from a measurement or a finite-element model where there is one."""

    ambient_temperature_K: float = Field(
        default=293.15, gt=0.0, description="temperature of everything at the drop, and of the "
        "rotor body and the frame the network gives its heat to ('20 degC' is accepted)")
    thermal_growth: bool = Field(
        default=True, description="feed the thermal growth back into the clearance and the "
        "duplex pair's preload (false: temperatures only)")
    sleeve_heat_capacity_J_per_K: float | None = Field(default=None, gt=0.0)
    inner_ring_heat_capacity_J_per_K: float | None = Field(default=None, gt=0.0)
    balls_heat_capacity_J_per_K: float | None = Field(default=None, gt=0.0)
    outer_ring_heat_capacity_J_per_K: float | None = Field(default=None, gt=0.0)
    housing_heat_capacity_J_per_K: float | None = Field(default=None, gt=0.0)
    inner_ring_to_balls_W_per_K: float | None = Field(default=None, gt=0.0)
    balls_to_outer_ring_W_per_K: float | None = Field(default=None, gt=0.0)
    outer_ring_to_housing_W_per_K: float | None = Field(default=None, gt=0.0)
    housing_to_ambient_W_per_K: float | None = Field(default=None, ge=0.0)
    sleeve_to_rotor_W_per_K: float | None = Field(default=None, ge=0.0)
    sliding_heat_to_sleeve: float = Field(
        default=0.5, ge=0.0, le=1.0, description="share of the rub's heat (cylinder, axial and "
        "end-face friction) that goes into the sleeve; the rest into the inner ring (Blok 1937: "
        "1/2 for like materials)")
    rolling_heat_to_balls: float = Field(
        default=0.5, ge=0.0, le=1.0, description="share of the bearing's own heat (ring torque, "
        "contact damping) that goes into the balls")
    rolling_heat_to_inner_ring: float = Field(
        default=0.25, ge=0.0, le=1.0, description="share of it into the inner ring; the rest "
        "into the outer ring")
    sleeve_expansion_per_K: float = Field(default=12e-6, ge=0.0, description="linear thermal "
                                          "expansion coefficient of the sleeve (steel)")
    ring_expansion_per_K: float = Field(default=12e-6, ge=0.0, description="of the rings "
                                        "(AISI 52100)")
    ball_expansion_per_K: float = Field(default=12e-6, ge=0.0, description="of the balls "
                                        "(steel; silicon nitride about 3e-6)")

    @model_validator(mode="after")
    def _check_shares(self) -> ThermalConfig:
        if self.rolling_heat_to_balls + self.rolling_heat_to_inner_ring > 1.0:
            raise ValueError(f"rolling_heat_to_inner_ring = {self.rolling_heat_to_inner_ring}: "
                             f"with rolling_heat_to_balls = {self.rolling_heat_to_balls} the "
                             "shares exceed 1 (allowed: their sum at most 1; the rest goes to "
                             "the outer ring)")
        return self


class StationConfig(_Section):
    """One auxiliary-bearing station: where it sits, its bearing, gap, friction and damping.

    A later station may leave its bearing, gap, friction and damping unset: it then repeats the
    first station's (and its μ_s the first's μ_s while its μ is the first's too)."""

    name: str = Field(pattern=STATION_NAME_PATTERN, description="the station's name in run "
                      "files, summaries and keys (lower-case letters, digits, _)")
    height_m: float = Field(description="signed distance of the AB plane above the centre of "
                            "mass (negative: below)")
    bearing: AuxiliaryBearingConfig | None = Field(
        default=None, description="its bearing, c_Tf and ring inertia; None: the first station's")
    radial_clearance_m: float | None = Field(
        default=None, gt=0.0, description="radial gap c = (d_i − d_R)/2; None: the first "
        "station's")
    friction_coefficient: float | None = Field(
        default=None, ge=0.0, description="kinetic rotor-ring coefficient μ; None: the first "
        "station's")
    static_friction_coefficient: float | None = Field(
        default=None, ge=0.0, description="μ_s ≥ μ; None means μ_s = μ (the paper's single μ), "
        "or the first station's μ_s where μ is the first station's too; a later station's μ_s "
        "below its μ is taken as μ")
    damping_coefficient_s: float | None = Field(
        default=None, ge=0.0, description="contact damping factor c_d: c = c_d · k_lin (Sopanen & "
        "Mikkola 2003); None: the first station's")
    support: SupportConfig | None = Field(
        default=None, description="the bearing's mount (outer ring and housing on "
        "spring-dampers); None: rigidly mounted. Not repeated from the first station")
    thermal: ThermalConfig | None = Field(
        default=None, description="the station's thermal network and thermal growth; None: "
        "none. A later station without one repeats the first's (its unset values estimated "
        "from its own geometry)")

    @property
    def mu_s(self) -> float:
        """μ_s of a complete station (see ``_Machine.resolved_stations``)."""
        s = self.static_friction_coefficient
        return self.friction_coefficient if s is None else s


# What a later station may leave to the first station's value.
INHERITED = ("bearing", "radial_clearance_m", "friction_coefficient", "damping_coefficient_s")
# Repeated from the first station too, but optional there (a thermal network at every station
# or at none: a later station cannot have one alone).
INHERITED_OPTIONAL = ("thermal",)


class AxialConfig(_Section):
    """The end face that carries the rotor's weight, and the friction laws of the contact."""

    station: str | None = Field(
        default=None, description="name of the station whose inner-ring end face carries the "
        "rotor's weight; None: the first station")
    gap_m: float = Field(gt=0.0, description="axial gap g_a to the inner-ring end face")
    face_radius_m: float | None = Field(
        default=None, gt=0.0, description="mean radius R_e of the end-face annulus; None: half "
        "the first station's bore d_i (schema 1's default, kept so that a case means the same "
        "in both schemas)")
    end_face_friction: Literal["torque", "lateral"] = Field(
        default="torque",
        description="end-face friction as a pure torque with slip R_e(Ω − β̇) (default), or the "
        "literal reading: a lateral force opposite Δv added to the cylinder friction (§6.4)",
    )
    cylinder_friction: Literal["separate", "literal"] = Field(
        default="separate",
        description="axial cylinder friction only without end-face contact (default) or always",
    )


class _Machine(_Frozen):
    # Not a _Section: a before-validator on every field would hide the model's name from the
    # discriminated union; the one number here is checked on its own.
    model: str = Field(description="the model's registry name (rotordrop.models)")
    gravity_m_s2: float = Field(default=9.81, ge=0.0)
    rotor: RotorConfig
    stations: tuple[StationConfig, ...] = Field(min_length=1)
    axial: AxialConfig

    _no_booleans_as_numbers = field_validator("gravity_m_s2", mode="before")(
        classmethod(_strict_bool))

    @model_validator(mode="after")
    def _check_stations(self) -> _Machine:
        names = [s.name for s in self.stations]
        for n in names:
            if names.count(n) > 1:
                raise ValueError(f"stations: the name {n!r} is given {names.count(n)} times (each "
                                 "station needs its own)")
        first = self.stations[0]
        if missing := [k for k in INHERITED if getattr(first, k) is None]:
            raise ValueError(f"stations.{first.name}: the first station needs "
                             f"{', '.join(missing)} (a later station may repeat the first's)")
        if first.mu_s < first.friction_coefficient:
            raise ValueError(f"stations.{first.name}.static_friction_coefficient = {first.mu_s}: "
                             f"must be >= friction_coefficient ({first.friction_coefficient})")
        # Messages start with the key they concern, under the machine ("KEY = VALUE: why"); the
        # case's messages put it into the key they name.
        for st in self.stations[1:]:
            if st.thermal is not None and first.thermal is None:
                raise ValueError(f"stations.{st.name}.thermal: only the first station "
                                 f"({first.name}) can start the thermal networks (allowed: a "
                                 "thermal table at the first station, which the later ones "
                                 "repeat or replace, or none)")
        if self.axial.station is not None and self.axial.station not in names:
            raise ValueError(f"axial.station = {self.axial.station!r}: no such station (the "
                             f"stations are {', '.join(names)})")
        resolved = self.resolved_stations()
        for st in resolved:
            if st.bearing.kind != "ball" and st.thermal is not None:
                raise ValueError(f"stations.{st.name}.thermal: a thermal network needs a ball "
                                 f"bearing (this station's is {st.bearing.kind}; model.md §12)")
        ax = resolved[self.axial_station]
        if ax.bearing.kind != "ball":
            repeats = (f"; it repeats station {first.name}'s bearing: give it its own"
                       if self.stations[self.axial_station].bearing is None else "")
            raise ValueError(f"stations.{ax.name}.bearing.kind = {ax.bearing.kind!r}: its end "
                             "face carries the rotor's weight, which a cylindrical roller "
                             "bearing or a bushing (radial only) cannot (allowed: a ball "
                             "bearing there; "
                             f"machine.axial.station names which station carries it{repeats})")
        return self

    def resolved_stations(self) -> tuple[StationConfig, ...]:
        """The stations with every value set: a later station's unset values are the first's.
        A later station's μ_s is at least its μ (schema 1's rule for the lower AB: a μ_s below
        μ, set or repeated, is taken as μ)."""
        first = self.stations[0]
        out = [first]
        for st in self.stations[1:]:
            update = {k: getattr(first, k) for k in (*INHERITED, *INHERITED_OPTIONAL)
                      if getattr(st, k) is None}
            mu = update.get("friction_coefficient", st.friction_coefficient)
            mu_s = st.static_friction_coefficient
            if mu_s is None:
                mu_s = first.mu_s if st.friction_coefficient is None else mu
            update["static_friction_coefficient"] = max(mu_s, mu)
            out.append(st.model_copy(update=update))
        # A bushing's geometry is its station's: the sleeve is the journal, the bore c wider.
        r_j = 0.5 * self.rotor.journal_diameter_m
        for i, st in enumerate(out):
            ab = st.bearing
            if ab is not None and ab.kind == "bushing":
                bound = ab.bushing.bound(r_j, st.radial_clearance_m)
                out[i] = st.model_copy(update={"bearing": ab.model_copy(update={"bushing": bound})})
        return tuple(out)

    @property
    def gravity_vector_m_s2(self) -> tuple[float, float, float]:
        """g times the gravity direction in the machine frame (z the spin axis, up)."""
        d = getattr(self, "gravity_direction", VERTICAL)
        return (self.gravity_m_s2 * d[0], self.gravity_m_s2 * d[1], self.gravity_m_s2 * d[2])

    @property
    def axial_station(self) -> int:
        """Index of the station whose end face carries the weight."""
        a = self.axial.station
        return 0 if a is None else [s.name for s in self.stations].index(a)

    @property
    def face_radius_m(self) -> float:
        """R_e: as given, else half the first station's bore, d_i = d_R + 2c (model.md §3)."""
        r = self.axial.face_radius_m
        if r is not None:
            return r
        c = self.stations[0].radial_clearance_m
        return 0.5 * (self.rotor.journal_diameter_m + 2.0 * c)


class DragConfig(_Section):
    """The torques that slow the spin between contacts (model.md §2, Eq. 2.7d): the machine's
    losses besides its auxiliary bearings, T_drag = −(T_0 + c_1 Ω + c_2 Ω²) for Ω > 0."""

    constant_N_m: float = Field(default=0.0, ge=0.0, description="T_0: seals, eddy currents of "
                                "the AMBs' remanence, a brake; needs stop.min_spin_speed_rad_s")
    linear_N_m_s: float = Field(default=0.0, ge=0.0, description="c_1: torque per spin speed "
                                "(N m per rad/s: viscous losses)")
    quadratic_N_m_s2: float = Field(default=0.0, ge=0.0, description="c_2: torque per spin speed "
                                    "squared (N m per (rad/s)²: windage)")

    @property
    def active(self) -> bool:
        return bool(self.constant_N_m or self.linear_N_m_s or self.quadratic_N_m_s2)


class DriveConfig(_Section):
    """A torque of the motor on the spin after the drop (0: the drive is off, the paper's case)."""

    torque_N_m: float = Field(default=0.0, description="along the spin (negative: a braking "
                              "torque, which needs stop.min_spin_speed_rad_s)")


class AMBPlaneConfig(_Section):
    """One radial AMB plane: where it acts on the rotor and its closed-loop law on the
    displacement there, F = −k w − c ẇ plus the static force that carries its share of the
    weight: fed forward (a PD law), or the integrator's −k_i ∫w dt (a PID law)."""

    name: str = Field(pattern=STATION_NAME_PATTERN)
    height_m: float = Field(description="signed distance of the plane above the centre of mass")
    stiffness_N_per_m: float = Field(gt=0.0, description="closed-loop stiffness k (the P gain "
                                     "times the current stiffness, less the negative stiffness)")
    damping_N_s_per_m: float = Field(default=0.0, ge=0.0, description="closed-loop damping c "
                                     "(the D gain)")
    residual_stiffness_N_per_m: float = Field(
        default=0.0, ge=0.0, description="negative stiffness of a permanent-magnet bias that "
        "stays when the coils lose power: +k_pm w, growing as the control force decays")
    integral_gain_N_per_m_s: float = Field(
        default=0.0, ge=0.0, description="k_i of a PID law, F = −k w − c ẇ − k_i ∫w dt: its "
        "integrator then carries the weight; 0: the static force is fed forward")


class AMBConfig(_Section):
    """The active magnetic bearings that hold the rotor until they fail (model.md §2, Eq. 2.3a):
    the run starts levitated, on the closed-form synchronous unbalance orbit, and the drop is
    the AMBs' failure at ``failure_time_s``."""

    planes: tuple[AMBPlaneConfig, ...] = Field(min_length=1, max_length=2)
    axial_stiffness_N_per_m: float | None = Field(
        default=None, gt=0.0, description="the thrust AMB's stiffness; None: no thrust AMB "
        "(the rotor falls onto the end face at once, the paper's drop)")
    axial_damping_N_s_per_m: float = Field(default=0.0, ge=0.0)
    failure_time_s: float = Field(default=0.0, ge=0.0, description="when the AMBs fail")
    decay_time_s: float = Field(default=0.0, ge=0.0, description="time constant of the "
                                "failed AMBs' force decay exp(−(t − t_f)/τ); 0: lost at once")
    failure: Literal["all", "plane", "axis"] = Field(
        default="all", description="what fails: every AMB, one radial plane (failed_plane), or "
        "one axis of every radial plane (failed_axis)")
    failed_plane: str | None = None
    failed_axis: Literal["x", "y"] | None = None
    levitated_start: bool = Field(
        default=True, description="start on the closed-form synchronous unbalance orbit at "
        "Ω(0) (initial_state's positions and velocities must then be left at 0)")

    @model_validator(mode="after")
    def _check(self) -> AMBConfig:
        names = [p.name for p in self.planes]
        if len(set(names)) != len(names):
            raise ValueError(f"planes: the name {names[0]!r} is given twice")
        if len(self.planes) == 2 and self.planes[0].height_m == self.planes[1].height_m:
            raise ValueError(f"planes.{names[1]}.height_m = {self.planes[1].height_m}: the two "
                             "planes need different heights")
        if self.failure == "plane" and self.failed_plane not in names:
            raise ValueError(f"failed_plane = {self.failed_plane!r}: with failure = 'plane', "
                             f"name the plane that fails ({', '.join(names)})")
        if self.failure == "axis" and self.failed_axis is None:
            raise ValueError("failed_axis = None: with failure = 'axis', name it ('x' or 'y')")
        if self.failure != "plane" and self.failed_plane is not None:
            raise ValueError(f"failed_plane = {self.failed_plane!r}: only with failure = 'plane' "
                             f"(failure is {self.failure!r})")
        if self.failure != "axis" and self.failed_axis is not None:
            raise ValueError(f"failed_axis = {self.failed_axis!r}: only with failure = 'axis' "
                             f"(failure is {self.failure!r})")
        if self.axial_stiffness_N_per_m is None and self.axial_damping_N_s_per_m > 0.0:
            raise ValueError(f"axial_damping_N_s_per_m = {self.axial_damping_N_s_per_m}: needs "
                             "axial_stiffness_N_per_m")
        return self


class Rigid3DOFMachine(_Machine):
    """Model rigid_3dof (the paper's model A): the rotor tilts about its centre of mass, which
    holds still laterally; one station above it."""

    model: Literal["rigid_3dof"]
    rotor: RotorConfig
    stations: tuple[StationConfig, ...] = Field(min_length=1, max_length=1)

    @model_validator(mode="before")
    @classmethod
    def _vertical(cls, data: Any) -> Any:
        # The free rotor's machine settings: accepted at what the paper's machine is (a machine
        # of model rigid_5dof dumped and switched to this model), refused otherwise.
        if not isinstance(data, dict):
            return data
        d = data.get("gravity_direction")
        if d is not None:
            try:
                vertical = tuple(float(c) for c in d) == VERTICAL
            except (TypeError, ValueError):
                vertical = False
            if not vertical:
                raise ValueError(f"gravity_direction = {d!r}: model rigid_3dof is the paper's "
                                 "vertical rotor; a horizontal or inclined one is model rigid_5dof")
        if data.get("amb") is not None:
            raise ValueError("amb: model rigid_3dof is the paper's drop, the AMBs gone at t = 0; "
                             "a levitated start and an AMB failure are model rigid_5dof's")
        for name, section in (("drag", DragConfig), ("drive", DriveConfig)):
            v = data.get(name)
            if v is None:
                continue
            try:
                neutral = section.model_validate(v) == section()
            except (TypeError, ValueError):
                neutral = False
            if not neutral:
                raise ValueError(f"{name} = {v!r}: model rigid_3dof is the paper's machine, with "
                                 "nothing but its AB acting on the spin; a coast-down is model "
                                 "rigid_5dof")
        return {k: v for k, v in data.items()
                if k not in ("gravity_direction", "drag", "drive", "amb")}

    @model_validator(mode="after")
    def _station_above(self) -> Rigid3DOFMachine:
        if self.stations[0].support is not None:
            raise ValueError(f"stations.{self.stations[0].name}.support: model rigid_3dof is the "
                             "paper's rigidly mounted AB; a supported one is model rigid_5dof")
        if self.stations[0].height_m <= 0.0:
            raise ValueError(f"stations.{self.stations[0].name}.height_m = "
                             f"{self.stations[0].height_m}: model rigid_3dof's station sits above "
                             "the centre of mass (allowed: > 0 m)")
        return self


class _FreeRotorMachine(_Machine):
    """What a free rotor's machine has besides its stations (models rigid_5dof and flexible):
    gravity in any direction, the spin's own torques, the AMBs that hold it until they fail."""

    gravity_direction: tuple[float, float, float] = Field(
        default=VERTICAL, description="unit vector of gravity in the machine frame, "
        "whose z is the spin axis (up the rotor, towards the first station): (0, 0, -1) the "
        "paper's vertical rotor, (0, -1, 0) a horizontal one")
    drag: DragConfig = Field(default_factory=DragConfig, description="the spin's losses "
                             "besides the ABs (a coast-down); none by default, as in the paper")
    drive: DriveConfig = Field(default_factory=DriveConfig)
    amb: AMBConfig | None = Field(default=None, description="the AMBs and their failure; None: "
                                  "the paper's drop, all forces lost at t = 0")

    @property
    def spin_torque(self) -> bool:
        """True when a drag or a drive acts on the spin (the run file then has their energy)."""
        return self.drag.active or self.drive.torque_N_m != 0.0

    @model_validator(mode="after")
    def _free_rotor_machine(self) -> _FreeRotorMachine:
        norm = sum(c * c for c in self.gravity_direction) ** 0.5
        if abs(norm - 1.0) > 1e-9:
            raise ValueError(f"gravity_direction = {list(self.gravity_direction)}: must be a unit "
                             f"vector (its length is {norm:.9g})")
        if self.gravity_direction[2] > 0.0:
            raise ValueError(f"gravity_direction = {list(self.gravity_direction)}: its z part must "
                             "be <= 0 (the end face that takes the weight is below the rotor; "
                             "one above is not modelled)")
        if self.axial.end_face_friction != "torque":
            raise ValueError(f"axial.end_face_friction: model {self.model} supports 'torque' only")
        st = self.stations
        if st[0].height_m <= 0.0:
            raise ValueError(f"stations.{st[0].name}.height_m = {st[0].height_m}: the first "
                             "station sits above the centre of mass (allowed: > 0 m)")
        if len(st) > 1 and st[1].height_m >= 0.0:
            raise ValueError(f"stations.{st[1].name}.height_m = {st[1].height_m}: the second "
                             "station sits below the centre of mass (allowed: < 0 m)")
        return self


class Rigid5DOFMachine(_FreeRotorMachine):
    """Model rigid_5dof (the paper's model B): the free rigid rotor; a station above the centre
    of mass and, optionally, one below."""

    model: Literal["rigid_5dof"]
    rotor: Rotor5DOFConfig
    stations: tuple[StationConfig, ...] = Field(min_length=1, max_length=2)

    @model_validator(mode="after")
    def _stations_above_below(self) -> Rigid5DOFMachine:
        st = self.stations
        if self.amb is not None and len(self.amb.planes) == 1 and not (
                self.rotor.center_of_mass_fixed):
            raise ValueError("amb.planes: a free rotor needs two radial AMB planes (one plane "
                             "holds it only with rotor.center_of_mass_fixed = true)")
        if self.amb is not None and len(self.amb.planes) == 1 and (
                self.amb.planes[0].height_m == 0.0):
            raise ValueError(f"amb.planes.{self.amb.planes[0].name}.height_m = 0.0: a single "
                             "plane at the held centre of mass cannot hold the rotor's tilt")
        for k, s in enumerate(st):
            if s.support is None or s.support.axial_stiffness_N_per_m is None:
                continue
            if k != self.axial_station:
                raise ValueError(f"stations.{s.name}.support.axial_stiffness_N_per_m = "
                                 f"{s.support.axial_stiffness_N_per_m}: only the station whose end "
                                 f"face carries the weight ({st[self.axial_station].name}) has "
                                 "an axial support")
            if len(st) > 1:
                # One axial friction interface serves every station: with an axial mount it
                # would slip against that housing at the other station too.
                raise ValueError(f"stations.{s.name}.support.axial_stiffness_N_per_m = "
                                 f"{s.support.axial_stiffness_N_per_m}: an axial mount needs a "
                                 "machine of one station (the other station's axial friction, "
                                 "against the frame, is not modelled apart)")
        return self

    @property
    def couple_unbalance(self) -> float:
        c = self.rotor.couple_unbalance_kg_m2
        return self.rotor.unbalance_kg_m * self.stations[0].height_m if c is None else c


class NodeUnbalance(_Section):
    """An unbalance at a node of a flexible rotor: m e, and its angle at θ = 0."""

    node: int = Field(ge=0, description="the finite-element node it sits at")
    unbalance_kg_m: float = Field(ge=0.0)
    phase_rad: float = 0.0


class FlexibleRotorConfig(_Section):
    """The flexible rotor of model ``flexible`` (model.md §13): a finite-element shaft, reduced
    by Craig–Bampton with the two stations' nodes as the boundary."""

    finite_elements: str = Field(description="the rotor's matrices: an .npz file (M, K, G, "
                                 "nodes_m, optionally C; 6 DOF per node in ROSS's order) or "
                                 "'module:function' returning a ross.Rotor or a rotordrop.fe."
                                 "FERotor")
    n_modes: int = Field(default=12, ge=0, le=200, description="fixed-interface modes kept")
    shaft_damping_ratio: float = Field(default=0.0, ge=0.0, lt=1.0, description="the shaft's "
                                       "own damping: stiffness-proportional, this ratio at the "
                                       "first retained fixed-interface mode")
    journal_diameter_m: float = Field(gt=0.0, description="rotor (sleeve) diameter d_R at the "
                                      "ABs")
    unbalance: tuple[NodeUnbalance, ...] = Field(default=(), description="unbalances at nodes")

    # The rigid body's values, from the finite elements (what the metrics, the checks and the
    # rigid equivalent read).
    @property
    def mass_kg(self) -> float:
        from .fe import load

        return load(self.finite_elements).mass_kg

    @property
    def polar_inertia_kg_m2(self) -> float:
        from .fe import load

        return load(self.finite_elements).polar_inertia_kg_m2

    @property
    def transverse_inertia_kg_m2(self) -> float:
        from .fe import load

        return load(self.finite_elements).transverse_inertia_kg_m2

    @property
    def unbalance_kg_m(self) -> float:
        return float(sum(u.unbalance_kg_m for u in self.unbalance))


class FlexibleMachine(_FreeRotorMachine):
    """Model flexible: a finite-element rotor on two stations (model.md §13), rigid axially
    and in spin, its lateral motion reduced; stations and AMB planes at nodes (``height_m``:
    the node's axial position above the rotor's centre of mass)."""

    model: Literal["flexible"]
    rotor: FlexibleRotorConfig
    stations: tuple[StationConfig, ...] = Field(min_length=2, max_length=2)

    @model_validator(mode="after")
    def _flexible_stations(self) -> FlexibleMachine:
        for s in self.stations:
            if s.support is not None:
                raise ValueError(f"stations.{s.name}.support: model flexible has no supports "
                                 "yet (allowed: none)")
        if self.amb is not None and len(self.amb.planes) != 2:
            raise ValueError(f"amb.planes: {len(self.amb.planes)} given; a free flexible rotor "
                             "needs two radial AMB planes (allowed: 2)")
        return self


Machine = Annotated[Rigid3DOFMachine | Rigid5DOFMachine | FlexibleMachine,
                    Field(discriminator="model")]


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
    """Dormand-Prince 5(4) settings and the stick-slip numerics (model.md §6.2, §8).

    The step caps in contact follow the frame unless set (``touchdown.pack.step_policy``):
    turning with the spin, a synchronous whirl is steady and the error control takes steps of
    about 0.45 ms, which the inertial frame's caps (0.1 ms, a tenth of the contact period) would
    cut short, so the spin frame's are 1 ms and half the period (docs/architecture.md, The
    integrator). :data:`PRE_SPIN_FRAME_SOLVER` is the policy of every rotordrop before it."""

    rtol: float = Field(default=1e-6, gt=1e-13, lt=1e-1)
    atol_position_m: float = Field(default=1e-10, gt=0.0)
    atol_velocity_m_s: float = Field(default=1e-7, gt=0.0)
    atol_angle_rad: float = Field(default=1e-7, gt=0.0)
    atol_speed_rad_s: float = Field(default=1e-5, gt=0.0)
    first_step_s: float = Field(default=1e-6, gt=0.0)
    max_step_free_s: float = Field(default=1e-4, gt=0.0, description="max step without contact")
    max_step_contact_s: float | None = Field(
        default=None, gt=0.0, description="max step in contact; None: 1e-3 s in the spin frame, "
        "1e-4 s in the inertial one")
    contact_period_fraction: float | None = Field(
        default=None, gt=0.0, le=1.0, description="max step in contact / 2π√(M_e/k_lin); None: "
        "0.5 in the spin frame, 0.1 in the inertial one")
    min_step_s: float = Field(default=1e-14, gt=0.0)
    max_steps: int = Field(default=20_000_000, ge=1)
    stick_hysteresis: float = Field(
        default=0.01, ge=0.0, lt=1.0, description="stick is left when the bound is exceeded by this"
    )
    stick_velocity_m_s: float = Field(
        default=1e-3, gt=0.0, description="|Δv| below which a contact may start in stick"
    )
    baumgarte_time_s: float = Field(
        default=1e-3, gt=0.0, description="τ_B of the stick drift correction (§6.2)"
    )
    frame: Literal["auto", "spin", "inertial"] = Field(
        default="auto", description="coordinates each step is taken in: 'spin' turns with "
        "the rotor's spin (a synchronous whirl is then steady, and the steps long), 'inertial' "
        "does not, 'auto' is 'spin' for a rigid rotor with gravity along its spin axis and "
        "'inertial' otherwise (a rotor resting at the bottom of its AB is steady there; a "
        "flexible rotor's lateral motion is in its modes, which do not turn); the results "
        "agree to the tolerances (docs/architecture.md, The integrator)")


# The step caps in contact of each frame, (max step [s], contact period fraction), where a case
# leaves them unset (``touchdown.pack.step_policy``): the inertial frame's are those of every
# rotordrop before the spin frame.
STEP_CAPS: dict[str, tuple[float, float]] = {"spin": (1e-3, 0.5), "inertial": (1e-4, 0.1)}

# The step policy of every rotordrop before the spin frame (a stored case that has no
# ``solver.frame`` ran with it): steps in the inertial frame with its caps. With it a run steps
# as those versions did (its numbers differ from theirs by rounding only: tests/regression pins).
PRE_SPIN_FRAME_SOLVER: dict[str, Any] = {
    "frame": "inertial", "max_step_contact_s": STEP_CAPS["inertial"][0],
    "contact_period_fraction": STEP_CAPS["inertial"][1]}


# The solver section's keys when ``frame`` was added: every stored dump of then has them all.
_SOLVER_FIELDS_BEFORE_THE_FRAME = (
    "rtol", "atol_position_m", "atol_velocity_m_s", "atol_angle_rad", "atol_speed_rad_s",
    "first_step_s", "max_step_free_s", "max_step_contact_s", "contact_period_fraction",
    "min_step_s", "max_steps", "stick_hysteresis", "stick_velocity_m_s", "baumgarte_time_s")


def with_pre_spin_frame_policy(data: dict[str, Any]) -> dict[str, Any]:
    """A stored case (a full dump: its solver section states every setting) written before
    ``solver.frame`` existed, with the frame it was integrated in, the inertial one; any other
    content unchanged. Its caps are stated in it already."""
    solver = data.get("solver")
    if not isinstance(solver, dict) or "frame" in solver:
        return data
    if not set(_SOLVER_FIELDS_BEFORE_THE_FRAME) <= set(solver):
        return data  # a sparse case (a preset's parameters): today's defaults apply
    return {**data, "solver": {**solver, "frame": PRE_SPIN_FRAME_SOLVER["frame"]}}


class OutputConfig(_Section):
    """What a run keeps and how (none of it changes a simulated number but the sample rate)."""

    rate_hz: float = Field(default=10_000.0, gt=0.0, description="sample rate of the series")
    contact_log: bool = Field(
        default=True, description="write the contact log (every contact's onset, end and peaks) "
        "beside the resampled series")
    in_memory_mb: float = Field(
        default=256.0, ge=0.0, description="planned output size above which the samples go to a "
        "file as the run goes (memory then stays bounded whatever the end time)")
    progress_segments: int = Field(
        default=100, ge=1, le=100_000, description="how often the kernel returns to report "
        "progress (segments of the end time)")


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
    min_spin_speed_rad_s: float | None = Field(
        default=None, gt=0.0, description="stop once the spin has run down below this (a "
        "coast-down: termination spun_down); None: run to t_end_s"
    )


class LimitsConfig(_Section):
    """What the auxiliary bearings must withstand in this drop: each limit set is a criterion
    of the run's verdict (pass or fail, per criterion and overall, in the summary, the CLI and
    the report); none set, no verdict."""

    max_contact_pressure_Pa: float | None = Field(
        default=None, gt=0.0, description="largest Hertz contact pressure at any race of any "
        "station")
    max_normal_force_over_C0: float | None = Field(
        default=None, gt=0.0, description="largest normal force over the bearing's static "
        "rating C0, at any station")
    max_backward_whirl_s: float | None = Field(
        default=None, ge=0.0, description="time in backward whirl (the filtered whirl speed "
        "below 0 in radial contact) at any station; a run stopped in backward whirl fails it "
        "(its whirl would go on)")
    max_temperature_K: float | None = Field(
        default=None, gt=0.0, description="hottest node of any station's thermal network "
        "(e.g. the grease's or the steel's tempering limit; '150 degC' is accepted); needs "
        "the thermal networks")
    min_drops: float | None = Field(
        default=None, gt=0.0, description="drops like this one every station must allow "
        "(Palmgren–Miner against the ISO 281 rating life, model.md §9.8); a run stopped in "
        "backward whirl fails it (the drop's damage would go on)")

    @property
    def any(self) -> bool:
        return any(v is not None for v in self.model_dump().values())


class AnalysisConfig(_Section):
    """Post-processing definitions (model.md §9; the quantitative details are ASSUMPTIONs)."""

    force_windows_s: tuple[tuple[float, float], ...] = Field(
        default=DEFAULT_FORCE_WINDOWS,
        description="[start, end) windows of the maximum-force metrics (the paper's three; "
        "left at these, the last one ends with a run longer than 20 s)",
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
    shaft_nodes: tuple[int, ...] = Field(
        default=(), description="model flexible: the nodes whose largest displacement the "
        "summary gives (max_shaft_deflection_node_<k>_m) and analysis.shaft.node_displacements "
        "returns")
    early_window_s: float = Field(
        default=0.05, gt=0.0, description="the first rub-impacts: contacts and force in [0, this)"
    )
    force_threshold_N: float = Field(
        default=800e3, gt=0.0, description="report when F_n first exceeds this (the paper's "
        "800 kN at c_Tf = 2)",
    )
    contact_pressure_limit_Pa: float | None = Field(
        default=None, gt=0.0, description="report the time each station's largest Hertz "
        "contact pressure spends above this (beside the bearing model's validity pressure, "
        "ISO 76's 4.2 GPa by default)",
    )
    limits: LimitsConfig = Field(default_factory=LimitsConfig, description="the verdict's "
                                 "criteria (does the auxiliary bearing survive this drop?)")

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
    machine: Machine
    initial_state: InitialStateConfig
    solver: SolverConfig = SolverConfig()
    stop: StopConfig = StopConfig()
    analysis: AnalysisConfig = AnalysisConfig()
    output: OutputConfig = OutputConfig()

    @model_validator(mode="before")
    @classmethod
    def _registry_name(cls, data: Any) -> Any:
        # The paper's letters are accepted for machine.model and stored as registry names, so
        # that a case's hash does not depend on which name it was given by.
        m = data.get("machine") if isinstance(data, dict) else None
        if isinstance(m, dict) and isinstance(m.get("model"), str) and m["model"] in MODEL_ALIASES:
            data = {**data, "machine": {**m, "model": MODEL_ALIASES[m["model"]]}}
        return data

    @model_validator(mode="after")
    def _check_consistency(self) -> Config:
        if self.schema_version != SCHEMA_VERSION:
            raise ValueError(f"schema_version must be {SCHEMA_VERSION}, got {self.schema_version}")
        if self.stop.stop_on_backward_whirl and self.stop.whirl_check_window_s > (
            self.stop.whirl_check_time_s
        ):
            raise ValueError("stop.whirl_check_window_s must not exceed stop.whirl_check_time_s")
        s = self.initial_state
        if self.model == "rigid_3dof" and any(
                (s.tilt_x_rad, s.tilt_y_rad, s.tilt_rate_x_rad_s, s.tilt_rate_y_rad_s)):
            raise ValueError("initial_state.tilt_* need machine.model = 'rigid_5dof' (model "
                             "rigid_3dof's state is the AB point: use x_m, y_m, vx_m_s, vy_m_s)")
        if self.analysis.shaft_nodes and self.model != "flexible":
            raise ValueError(f"analysis.shaft_nodes = {list(self.analysis.shaft_nodes)}: only "
                             "model flexible has a shaft's nodes (allowed here: none)")
        amb = getattr(self.machine, "amb", None)
        if amb is not None and amb.levitated_start:
            given = [k for k in ("x_m", "y_m", "vx_m_s", "vy_m_s", "tilt_x_rad", "tilt_y_rad",
                                 "tilt_rate_x_rad_s", "tilt_rate_y_rad_s") if getattr(s, k)]
            if given:
                raise ValueError(f"initial_state.{given[0]} = {getattr(s, given[0])}: the "
                                 "levitated start (machine.amb.levitated_start) sets the rotor's "
                                 "state; leave it at 0, or set levitated_start = false")
        floor = self.stop.min_spin_speed_rad_s
        if floor is not None and floor >= s.spin_speed_rad_s:
            raise ValueError(f"stop.min_spin_speed_rad_s = {floor}: must be below "
                             f"initial_state.spin_speed_rad_s ({s.spin_speed_rad_s})")
        m = self.machine
        if floor is None and getattr(m, "spin_torque", False) and (
                m.drag.constant_N_m > 0.0 or m.drive.torque_N_m < 0.0):
            which = ("machine.drag.constant_N_m" if m.drag.constant_N_m > 0.0
                     else "machine.drive.torque_N_m")
            raise ValueError(f"{which}: a constant drag or brake would turn the spin back at "
                             "standstill; set stop.min_spin_speed_rad_s (the coast-down ends "
                             "there)")
        t_max = self.analysis.limits.max_temperature_K
        if t_max is not None and m.stations[0].thermal is None:
            raise ValueError(f"analysis.limits.max_temperature_K = {t_max}: needs the stations' "
                             f"thermal networks (machine.stations.{m.stations[0].name}.thermal)")
        return self

    # ---- derived ----------------------------------------------------------------------------
    @property
    def model(self) -> str:
        """The registry name of the case's model (``rotordrop.models``)."""
        return self.machine.model

    @property
    def case_name(self) -> str:
        """What titles call this case: its ``name``, else its parameter set."""
        return self.name or self.parameter_set

    # ---- overrides --------------------------------------------------------------------------
    def with_overrides(self, overrides: dict[str, Any] | None = None, **kw: Any) -> Config:
        """A new validated config with dotted keys replaced, e.g.
        ``{"machine.stations.upper.friction_coefficient": 0.2}`` or a schema-1 key such as
        ``{"geometry.radial_clearance_m": "0.2 mm"}`` (units converted as everywhere else).

        Raises ``ConfigError`` (a ``ValueError``) naming every bad key, value and what is
        allowed."""
        from .overrides import apply_case_overrides

        return apply_case_overrides(self, {**(overrides or {}), **kw})

    def canonical_json(self) -> str:
        return json.dumps(self.model_dump(mode="json"), sort_keys=True, separators=(",", ":"))


def _segment(item: Any, i: int) -> str:
    """A list item's key part: a station by its name, anything else by its index."""
    return item["name"] if isinstance(item, dict) and isinstance(item.get("name"), str) else str(i)


def flatten_dotted(data: dict[str, Any], prefix: str = ""):
    """(dotted key, value) of every leaf of a nested dict, depth first, in order; a list of
    tables (the stations) is walked item by item, each under its name."""
    for k, v in data.items():
        if isinstance(v, dict):
            yield from flatten_dotted(v, f"{prefix}{k}.")
        elif isinstance(v, (list, tuple)) and v and all(isinstance(x, dict) for x in v):
            for i, x in enumerate(v):
                yield from flatten_dotted(x, f"{prefix}{k}.{_segment(x, i)}.")
        else:
            yield f"{prefix}{k}", v


def _children(node: Any, part: str) -> list[Any] | None:
    """The items of a list of tables that a key part names: a name, an index, or ``*`` (all)."""
    if not (isinstance(node, (list, tuple)) and all(isinstance(x, dict) for x in node)):
        return None
    if part == "*":
        return list(node)
    hit = [x for i, x in enumerate(node) if part in (_segment(x, i), str(i))]
    return hit[:1] or None


def set_dotted(data: dict[str, Any], key: str, value: Any) -> None:
    """Set ``data[a][b][c] = value`` for key "a.b.c", refusing keys that do not exist. In a list
    of tables (the stations) a part names one item by its name or index, or all of them (*)."""
    parts = key.split(".")
    nodes: list[Any] = [data]
    for i, part in enumerate(parts[:-1]):
        nxt: list[Any] = []
        for node in nodes:
            if isinstance(node, dict) and part in node:
                child = node[part]
                if child is None:
                    child = node[part] = {}
                if isinstance(child, tuple):
                    child = node[part] = list(child)
                nxt.append(child)
            elif (items := _children(node, part)) is not None:
                nxt.extend(items)
            else:
                raise KeyError(f"unknown configuration key {'.'.join(parts[: i + 1])!r} (in {key!r})")
        nodes = nxt
    for node in nodes:
        if not isinstance(node, dict) or parts[-1] not in node:
            raise KeyError(f"unknown configuration key {key!r}")
    for node in nodes:
        node[parts[-1]] = value


def get_dotted(data: dict[str, Any], key: str) -> Any:
    """The value at a dotted key (a list part as in :func:`set_dotted`, one item); KeyError if
    there is none."""
    node: Any = data
    for part in key.split("."):
        if isinstance(node, dict) and part in node:
            node = node[part]
        elif (items := _children(node, part)) is not None and part != "*":
            node = items[0]
        else:
            raise KeyError(f"unknown configuration key {key!r}")
    return node


@dataclass(frozen=True)
class Station:
    """One auxiliary-bearing station of a case, resolved: what the packers, the metrics and the
    checks read."""

    index: int
    name: str
    bearing: AuxiliaryBearingConfig
    height_m: float  # signed distance of the AB plane above the centre of mass
    clearance_m: float
    mu: float
    mu_s: float
    c_d: float
    carries_axial: bool  # its inner ring's end face takes the rotor's weight
    support: SupportConfig | None = None  # None: rigidly mounted
    thermal: ThermalConfig | None = None  # None: no thermal network


def stations(cfg: Config) -> tuple[Station, ...]:
    """The case's auxiliary-bearing stations in order (the first carries today's bare keys)."""
    m = cfg.machine
    ax = m.axial_station
    return tuple(Station(k, s.name, s.bearing, s.height_m, s.radial_clearance_m,
                         s.friction_coefficient, s.mu_s, s.damping_coefficient_s, k == ax,
                         s.support, s.thermal)
                 for k, s in enumerate(m.resolved_stations()))


def friction_tag(cfg: Config) -> str:
    """The case's ring friction as a person reads it: "c_Tf = …" of its first station with a
    ring (a bushing has none), else the first station's "μ = …"."""
    for st in cfg.machine.resolved_stations():
        if st.bearing.friction_torque_coefficient is not None:
            return f"c_Tf = {st.bearing.friction_torque_coefficient:g}"
    return f"μ = {cfg.machine.resolved_stations()[0].friction_coefficient:g}"


def force_windows(cfg: Config) -> list[list[float]]:
    """The force windows of a case's metrics: ``analysis.force_windows_s``, whose default last
    window [5, 20) s follows a longer run to its end time (a coast-down of minutes)."""
    w = [[float(a), float(b)] for a, b in cfg.analysis.force_windows_s]
    if tuple(map(tuple, w)) == DEFAULT_FORCE_WINDOWS and cfg.stop.t_end_s > w[-1][1]:
        w[-1][1] = float(cfg.stop.t_end_s)
    return w


def has_amb(cfg: Config) -> bool:
    """True when the case's rotor is held by AMBs until they fail (``machine.amb``)."""
    return getattr(cfg.machine, "amb", None) is not None


def has_spin_torque(cfg: Config) -> bool:
    """True when a drag or a drive acts on the spin (model rigid_5dof's ``drag``, ``drive``)."""
    return bool(getattr(cfg.machine, "spin_torque", False))


def has_thermal(cfg: Config) -> bool:
    """True when the case's stations have thermal networks (``stations.<name>.thermal``): its
    state and run files carry their temperatures."""
    return cfg.machine.stations[0].thermal is not None


def has_supports(cfg: Config) -> bool:
    """True when a station of the case sits on a support (its run files carry the supports'
    states and forces)."""
    return any(s.support is not None for s in cfg.machine.stations)
