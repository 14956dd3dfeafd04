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

from ..config import Config, stations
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


def contact_state_violations(ds: xr.Dataset, cfg: Config) -> dict[str, Any]:
    """Counts of output samples where a contact flag or its friction contradicts the geometry.

    Keys (each with a ``_first_s`` companion, the time of the first such sample, NaN if none):
    ``radial_off_penetrating``, ``axial_off_penetrating``, ``frictionless_sliding``,
    ``cylinder_sliding_against_its_direction``, ``face_sliding_against_its_direction``; a
    station after the first has its own radial ones, ending ``_at_<station>``. Read block by
    block (bounded memory).
    """
    v_stick = cfg.solver.stick_velocity_m_s
    sts = stations(cfg)
    radial = [(st, "" if st.index == 0 else f"_at_{st.name}") for st in sts]
    station_names = ["radial_contact", "radial_deflection", "normal_force", "sliding_velocity",
                     "tangential_friction", "cylinder_mode"]
    names = ["time", *station_names, "axial_contact", "axial_deflection", "face_mode",
             "face_slip_velocity"]
    names = [name for name in names if name in ds]
    counts: dict[str, int] = {}
    first: dict[str, float] = {}
    runs = {f"cylinder_sliding_against_its_direction{at}": _LongRuns(WRONG_WAY_SLIP_S)
            for _, at in radial if "cylinder_mode" in ds}
    if "face_mode" in ds:
        runs["face_sliding_against_its_direction"] = _LongRuns(WRONG_WAY_SLIP_S)

    def tally(name: str, t: np.ndarray, bad: np.ndarray) -> None:
        idx = np.flatnonzero(bad)
        counts[name] = counts.get(name, 0) + int(idx.size)
        if idx.size and name not in first:
            first[name] = float(t[idx[0]])
        counts.setdefault(name, 0)

    def wrong_way(key: str, t, flag, mode, velocity) -> None:
        # A slipping interface must slip the way its mode says, or its friction creates energy.
        runs[key].add(t, (flag == 1) & (mode != 0) & (mode * velocity < -v_stick))

    for _, _, var in blocks(ds, names, station=None):
        t = var["time"]
        tally("axial_off_penetrating", t, (var["axial_contact"] == 0)
              & (var["axial_deflection"] > AXIAL_BAND_M))
        if "face_mode" in var:
            wrong_way("face_sliding_against_its_direction", t, var["axial_contact"],
                      var["face_mode"], var["face_slip_velocity"])
        for st, at in radial:
            v = {name: _column(var[name], st.index) for name in station_names if name in var}
            # The deflections are the solver's own observables (r − c and −(z + g_a), clipped).
            tally(f"radial_off_penetrating{at}", t, (v["radial_contact"] == 0)
                  & (v["radial_deflection"] > RADIAL_BAND_OF_CLEARANCE * st.clearance_m))
            if st.mu > 0.0:
                tally(f"frictionless_sliding{at}", t, (v["radial_contact"] == 1)
                      & (v["normal_force"] > 0.0) & (np.abs(v["sliding_velocity"]) > v_stick)
                      & (v["tangential_friction"] == 0.0))
            if "cylinder_mode" in v:
                wrong_way(f"cylinder_sliding_against_its_direction{at}", t, v["radial_contact"],
                          v["cylinder_mode"], v["sliding_velocity"])
    out: dict[str, Any] = {}
    for name, count in counts.items():
        out[name] = count
        out[f"{name}_first_s"] = first.get(name, float("nan"))
    for name, r in runs.items():
        r.finish()
        out[name] = r.count
        out[f"{name}_first_s"] = r.first
    return out


def _column(values: np.ndarray, k: int) -> np.ndarray:
    """Station ``k``'s samples of a block (a dataset of one station may lack the dimension)."""
    if values.ndim == 2:
        return values[:, k]
    if k:
        raise ValueError(f"station {k} asked of a dataset without the station dimension")
    return values


def total_violations(counts: dict[str, Any]) -> int:
    return int(sum(v for k, v in counts.items() if not k.endswith("_first_s")))
