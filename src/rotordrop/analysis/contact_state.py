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
from ..touchdown.output import blocks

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


class _LongRuns:
    """``_longer_than`` fed block by block (a run still open at a block's end is carried into
    the next): the number of samples in runs lasting longer than the duration, and the time of
    the first such sample."""

    def __init__(self, duration_s: float) -> None:
        self.d = duration_s
        self.count = 0
        self.first = float("nan")
        self.open: list[float] | None = None  # [start time, last time, samples] of a run

    def add(self, t: np.ndarray, bad: np.ndarray) -> None:
        if not bad.size:
            return
        edges = np.flatnonzero(np.diff(np.concatenate([[0], bad.astype(np.int8), [0]])))
        for a, b in zip(edges[::2], edges[1::2], strict=True):
            run = [float(t[a]), float(t[b - 1]), float(b - a)]
            if self.open is not None:
                if a == 0:  # the carried run goes on
                    run = [self.open[0], run[1], self.open[2] + run[2]]
                else:
                    self._close(self.open)
                self.open = None
            if b == bad.size:
                self.open = run
            else:
                self._close(run)
        if self.open is not None and not bad[-1]:
            self._close(self.open)
            self.open = None

    def _close(self, run: list[float]) -> None:
        if run[1] - run[0] > self.d:
            self.count += int(run[2])
            if np.isnan(self.first):
                self.first = run[0]

    def finish(self) -> None:
        if self.open is not None:
            self._close(self.open)
            self.open = None


def _lower_settings(cfg: Config) -> tuple[float, float]:
    from ..config import lower_bearing_values

    low = lower_bearing_values(cfg)
    return float(low["clearance_m"]), float(low["mu"])


def contact_state_violations(ds: xr.Dataset, cfg: Config) -> dict[str, Any]:
    """Counts of output samples where a contact flag or its friction contradicts the geometry.

    Keys (each with a ``_first_s`` companion, the time of the first such sample, NaN if none):
    ``radial_off_penetrating``, ``axial_off_penetrating``, ``frictionless_sliding``,
    ``cylinder_sliding_against_its_direction``, ``face_sliding_against_its_direction`` and, for
    model B's lower AB, the ``_lower`` versions. Read block by block (bounded memory).
    """
    v_stick = cfg.solver.stick_velocity_m_s
    c = cfg.geometry.radial_clearance_m
    lower = "radial_contact_lower" in ds
    c_l, mu_l = _lower_settings(cfg) if lower else (0.0, 0.0)
    slips = [(flag, slot, velocity) for flag, slot, velocity in (
        ("radial_contact", "cylinder_mode", "sliding_velocity"),
        ("axial_contact", "face_mode", "face_slip_velocity"),
        ("radial_contact_lower", "cylinder_mode_lower", "sliding_velocity_lower"))
        if slot in ds and velocity in ds and flag in ds]
    names = {"time", "radial_contact", "radial_deflection", "axial_contact", "axial_deflection"}
    if cfg.friction.coefficient > 0.0:
        names |= {"normal_force", "sliding_velocity", "tangential_friction"}
    for trio in slips:
        names |= set(trio)
    if lower:
        names |= {"radial_contact_lower", "radial_deflection_lower", "normal_force_lower",
                  "sliding_velocity_lower", "tangential_friction_lower"}
    counts: dict[str, int] = {}
    first: dict[str, float] = {}
    runs = {f"{slot.replace('_mode', '')}_sliding_against_its_direction": _LongRuns(WRONG_WAY_SLIP_S)
            for _, slot, _ in slips}

    def tally(name: str, t: np.ndarray, bad: np.ndarray) -> None:
        idx = np.flatnonzero(bad)
        counts[name] = counts.get(name, 0) + int(idx.size)
        if idx.size and name not in first:
            first[name] = float(t[idx[0]])
        counts.setdefault(name, 0)

    for _, _, var in blocks(ds, sorted(names)):
        t = var["time"]
        # The deflections are the solver's own observables (r − c and −(z + g_a), clipped at 0).
        tally("radial_off_penetrating", t, (var["radial_contact"] == 0)
              & (var["radial_deflection"] > RADIAL_BAND_OF_CLEARANCE * c))
        tally("axial_off_penetrating", t, (var["axial_contact"] == 0)
              & (var["axial_deflection"] > AXIAL_BAND_M))
        if cfg.friction.coefficient > 0.0:
            tally("frictionless_sliding", t, (var["radial_contact"] == 1)
                  & (var["normal_force"] > 0.0) & (np.abs(var["sliding_velocity"]) > v_stick)
                  & (var["tangential_friction"] == 0.0))
        # A slipping interface must slip the way its mode says, or its friction creates energy.
        for flag, slot, velocity in slips:
            m = var[slot]
            runs[f"{slot.replace('_mode', '')}_sliding_against_its_direction"].add(
                t, (var[flag] == 1) & (m != 0) & (m * var[velocity] < -v_stick))
        if lower:
            tally("radial_off_penetrating_lower", t, (var["radial_contact_lower"] == 0)
                  & (var["radial_deflection_lower"] > RADIAL_BAND_OF_CLEARANCE * c_l))
            if mu_l > 0.0:
                tally("frictionless_sliding_lower", t, (var["radial_contact_lower"] == 1)
                      & (var["normal_force_lower"] > 0.0)
                      & (np.abs(var["sliding_velocity_lower"]) > v_stick)
                      & (var["tangential_friction_lower"] == 0.0))
    out: dict[str, Any] = {}
    for name, count in counts.items():
        out[name] = count
        out[f"{name}_first_s"] = first.get(name, float("nan"))
    for name, r in runs.items():
        r.finish()
        out[name] = r.count
        out[f"{name}_first_s"] = r.first
    return out


def total_violations(counts: dict[str, Any]) -> int:
    return int(sum(v for k, v in counts.items() if not k.endswith("_first_s")))
