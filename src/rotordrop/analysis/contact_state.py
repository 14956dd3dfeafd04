"""Contact flags against geometry: the check that a run's discrete state never contradicts it.

The normal forces follow the geometry, friction follows the flags (model.md §6), so a flag that
disagrees with the geometry gives a frictionless (or phantom) contact that no tolerance study
would reveal. This module counts, on a run's output samples, every sample whose flag says "off"
while the rotor penetrates beyond a small band, every sliding contact whose friction is
exactly zero although it carries load and μ > 0, and every contact slipping faster than the
stick velocity against the direction its mode assumes for longer than 1 ms (its friction would
create energy). The
solver repairs flags and slip directions as it goes (``n_contact_repairs``, ``n_slip_repairs``);
these counts are the independent check after the run.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import xarray as xr

from ..config import Config

RADIAL_BAND_OF_CLEARANCE = 1e-3  # a flag may lag the geometry by 0.1 % of the clearance ...
AXIAL_BAND_M = 1e-7  # ... or 0.1 µm axially
# A slip direction chosen at a zero crossing is checked at the next step end and turned if
# wrong, so a wrong-way slip may last a step or two; one lasting longer than this is a defect.
WRONG_WAY_SLIP_S = 1e-3


def _longer_than(t: np.ndarray, bad: np.ndarray, duration_s: float) -> np.ndarray:
    """The samples of ``bad`` that belong to a contiguous run lasting longer than duration_s."""
    out = np.zeros_like(bad)
    edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(np.int8), [0]])))
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        if t[b - 1] - t[a] > duration_s:
            out[a:b] = True
    return out


def _lower_settings(cfg: Config) -> tuple[float, float]:
    from ..touchdown.pack import lower_bearing_values

    low = lower_bearing_values(cfg)
    return float(low["clearance_m"]), float(low["mu"])


def contact_state_violations(ds: xr.Dataset, cfg: Config) -> dict[str, Any]:
    """Counts of output samples where a contact flag or its friction contradicts the geometry.

    Keys (each with a ``_first_s`` companion, the time of the first such sample, NaN if none):
    ``radial_off_penetrating``, ``axial_off_penetrating``, ``frictionless_sliding``,
    ``cylinder_sliding_against_its_direction``, ``face_sliding_against_its_direction`` and, for
    model B's lower AB, the ``_lower`` versions.
    """
    var = ds.variables  # plain arrays: no DataArray per access
    t = var["time"].values
    v_stick = cfg.solver.stick_velocity_m_s
    c = cfg.geometry.radial_clearance_m
    checks: dict[str, np.ndarray] = {}
    # The deflections are the solver's own observables (r − c and −(z + g_a), clipped at 0).
    checks["radial_off_penetrating"] = (var["radial_contact"].values == 0) & (
        var["radial_deflection"].values > RADIAL_BAND_OF_CLEARANCE * c)
    checks["axial_off_penetrating"] = (var["axial_contact"].values == 0) & (
        var["axial_deflection"].values > AXIAL_BAND_M)
    if cfg.friction.coefficient > 0.0:
        checks["frictionless_sliding"] = (
            (var["radial_contact"].values == 1) & (var["normal_force"].values > 0.0)
            & (np.abs(var["sliding_velocity"].values) > v_stick)
            & (var["tangential_friction"].values == 0.0))
    # A slipping interface must slip the way its mode says, or its friction creates energy.
    for flag, slot, velocity in (("radial_contact", "cylinder_mode", "sliding_velocity"),
                                 ("axial_contact", "face_mode", "face_slip_velocity"),
                                 ("radial_contact_lower", "cylinder_mode_lower",
                                  "sliding_velocity_lower")):
        if slot in ds and velocity in ds and flag in ds:
            m = var[slot].values
            checks[f"{slot.replace('_mode', '')}_sliding_against_its_direction"] = _longer_than(
                t, (var[flag].values == 1) & (m != 0) & (m * var[velocity].values < -v_stick),
                WRONG_WAY_SLIP_S)
    if "radial_contact_lower" in ds:
        c_l, mu_l = _lower_settings(cfg)
        checks["radial_off_penetrating_lower"] = (var["radial_contact_lower"].values == 0) & (
            var["radial_deflection_lower"].values > RADIAL_BAND_OF_CLEARANCE * c_l)
        if mu_l > 0.0:
            checks["frictionless_sliding_lower"] = (
                (var["radial_contact_lower"].values == 1) & (var["normal_force_lower"].values > 0.0)
                & (np.abs(var["sliding_velocity_lower"].values) > v_stick)
                & (var["tangential_friction_lower"].values == 0.0))
    out: dict[str, Any] = {}
    for name, bad in checks.items():
        idx = np.flatnonzero(bad)
        out[name] = int(idx.size)
        out[f"{name}_first_s"] = float(t[idx[0]]) if idx.size else float("nan")
    return out


def total_violations(counts: dict[str, Any]) -> int:
    return int(sum(v for k, v in counts.items() if not k.endswith("_first_s")))
