"""Invariants every touchdown must satisfy; a run that violates one is not a valid result.

Checked after every run (``simulate`` puts the verdict in the summary as ``valid_result`` and
``invalid_reasons``; the run file, the CLI, the report and the sweeps honour it):

* contact bookkeeping: radial contacts counted ⇔ time spent in radial contact ⇔ a first
  contact time ⇔ a whirl verdict other than ``no_contact``; the contact fraction in [0, 1];
* contact flags against the geometry (:mod:`.contact_state`): no sample penetrating beyond the
  band with its flag off, no loaded sliding contact with zero friction;
* every dissipated energy non-negative (each path's cumulative dissipation may dip by the
  stick drift correction only, a tolerance below);
* the energy balance E(t) + W_el(t) + Σ D(t) − W_u(t) = E(0) (kinetic + gravity energy E,
  elastic work into the ABs W_el, dissipation D, unbalance work W_u) within
  ``ENERGY_BALANCE_TOLERANCE`` of the energy turned over;
* the spin never gains more energy than the other forms could have given it (no drive acts on
  the rotor after the drop).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from ..config import Config
from .contact_state import contact_state_violations

# Relative to the energy turned over (initial energy + |unbalance work| + dissipation): the
# integrator's error on the balance is ~rtol; 1e-4 is a hundred times the default rtol.
ENERGY_BALANCE_TOLERANCE = 1e-4
DISSIPATION_PATHS = ("cylinder_friction", "axial_friction", "face_friction", "ring_friction",
                     "damping")


def mechanical_energy(ds: xr.Dataset, cfg: Config) -> np.ndarray:
    """Kinetic energy of rotor and inner rings plus the rotor's gravity energy, per sample.

    Model A (model.md Eq. 2.2, 2.4-2.8): ½ M_e |v_AB|² + ½ m ż² + m g z + ½ J_p Ω² + ½ J_IR β̇²
    with M_e = J_d / l²; model B (Eq. 2.3): ½ m |v_G|² + ½ J_d |ψ̇|² + ½ m ż² + m g z + ½ J_p Ω²
    + ½ J_IR β̇² per AB. The gyroscopic terms do no work.
    """
    var = ds.variables  # plain arrays: no DataArray per access
    r = cfg.rotor
    m, g = r.mass_kg, cfg.gravity_m_s2
    e = (0.5 * m * var["vz"].values ** 2 + m * g * var["z"].values
         + 0.5 * r.polar_inertia_kg_m2 * var["spin_speed"].values ** 2
         + 0.5 * cfg.auxiliary_bearing.ring_inertia_kg_m2 * var["inner_ring_speed"].values ** 2)
    if cfg.model == "B":
        from ..touchdown.pack import lower_bearing_values

        e = e + (0.5 * m * (var["vx0"].values ** 2 + var["vy0"].values ** 2)
                 + 0.5 * r.transverse_inertia_kg_m2 * (var["tilt_rate_x"].values ** 2
                                                       + var["tilt_rate_y"].values ** 2))
        if "inner_ring_speed_lower" in ds:
            j_l = lower_bearing_values(cfg)["bearing"].ring_inertia_kg_m2
            e = e + 0.5 * j_l * var["inner_ring_speed_lower"].values ** 2
        return e
    m_e = r.transverse_inertia_kg_m2 / r.bearing_distance_m ** 2
    return e + 0.5 * m_e * (var["vx"].values ** 2 + var["vy"].values ** 2)


def energy_balance(ds: xr.Dataset, cfg: Config,
                   e: np.ndarray | None = None) -> tuple[np.ndarray, float]:
    """(residual per sample, the energy turned over that it is measured against), in J; ``e``
    is the mechanical energy if the caller has it."""
    var = ds.variables  # plain arrays: no DataArray per access
    e = mechanical_energy(ds, cfg) if e is None else e
    dissipated = sum(var[f"energy_{k}"].values for k in DISSIPATION_PATHS)
    w_u = var["work_unbalance"].values
    residual = e + var["work_contact_elastic"].values + dissipated - w_u - e[0]
    scale = float(abs(e[0]) + np.max(np.abs(w_u)) + abs(dissipated[-1])) if e.size else 0.0
    return residual, scale


def check_invariants(ds: xr.Dataset, cfg: Config, summary: dict[str, Any],
                     stats: dict[str, float]) -> list[str]:
    """The reasons this run is not a valid result (empty: every invariant holds)."""
    var = ds.variables  # plain arrays: no DataArray per access
    reasons: list[str] = []
    n_rc = int(summary.get("n_radial_contacts", 0))
    t_rc = float(stats.get("contact_time_s", 0.0))
    first = float(stats.get("first_radial_contact_s", float("nan")))
    if (n_rc > 0) != (t_rc > 0.0) and not (n_rc > 0 and first >= stats.get("t_reached_s", 0.0)):
        reasons.append(f"contact bookkeeping: {n_rc} radial contacts counted but {t_rc:.6g} s "
                       "in radial contact")
    if (n_rc > 0) != np.isfinite(first):
        reasons.append(f"contact bookkeeping: {n_rc} radial contacts but first contact at {first}")
    frac = float(summary.get("contact_time_fraction", 0.0))
    if not 0.0 <= frac <= 1.0 + 1e-9:
        reasons.append(f"contact time fraction {frac:.6g} outside [0, 1]")
    if (summary.get("whirl_direction") == "no_contact") != (n_rc == 0):
        reasons.append(f"whirl verdict {summary.get('whirl_direction')!r} with {n_rc} radial "
                       "contacts")
    bad = contact_state_violations(ds, cfg)
    for key, count in bad.items():
        if not key.endswith("_first_s") and count:
            reasons.append(f"contact state: {count} samples {key.replace('_', ' ')} "
                           f"(first at {bad[key + '_first_s']:.6g} s)")
    if ds.sizes.get("time", 0) < 2:
        return reasons
    mech = mechanical_energy(ds, cfg)
    residual, scale = energy_balance(ds, cfg, mech)
    tol = ENERGY_BALANCE_TOLERANCE * max(scale, 1e-300)
    for k in DISSIPATION_PATHS:
        d = var[f"energy_{k}"].values
        if d.min() < -tol:
            i = int(np.argmin(d))
            reasons.append(f"negative dissipated energy: energy_{k} = {d[i]:.6g} J at "
                           f"{float(ds['time'].values[i]):.6g} s")
    worst = int(np.argmax(np.abs(residual)))
    if not np.all(np.isfinite(residual)) or abs(residual[worst]) > tol:
        reasons.append(f"energy balance: residual {residual[worst]:.6g} J at "
                       f"{float(ds['time'].values[worst]):.6g} s exceeds {tol:.3g} J "
                       f"({ENERGY_BALANCE_TOLERANCE:g} of {scale:.6g} J turned over)")
    jp = cfg.rotor.polar_inertia_kg_m2
    spin = var["spin_speed"].values
    gain = 0.5 * jp * (spin ** 2 - spin[0] ** 2)
    other0 = mech[0] - 0.5 * jp * spin[0] ** 2
    m, g = cfg.rotor.mass_kg, cfg.gravity_m_s2
    available = (other0 + np.maximum.accumulate(var["work_unbalance"].values)
                 + m * g * (var["z"].values[0] - np.minimum.accumulate(var["z"].values)) + tol)
    over = np.nonzero(gain > available)[0]
    if over.size:
        i = int(over[0])
        reasons.append(f"spin rose to {spin[i]:.6g} rad/s (from {spin[0]:.6g}) at "
                       f"{float(ds['time'].values[i]):.6g} s with no drive: more energy than the "
                       "other forms could give")
    return reasons
