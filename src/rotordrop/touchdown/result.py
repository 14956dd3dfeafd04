"""The result of one touchdown: an xarray Dataset plus termination, statistics and summary."""

from __future__ import annotations

import json
import shutil
import weakref
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import xarray as xr

from ..config import Config, Station, stations
from ..models.common import layout as L
from .output import column_max


@dataclass
class Result:
    """One touchdown run. ``termination`` is a value: ``completed``, ``backward_whirl``, …"""

    config: Config
    dataset: xr.Dataset
    termination: str
    stats: dict[str, float]
    summary: dict[str, Any] = field(default_factory=dict)
    # A run whose samples went to a temporary file (a long run): the file, its data digest,
    # and the finaliser that removes it when the result is closed or collected.
    store_path: Path | None = field(default=None, repr=False)
    store_digest: str | None = field(default=None, repr=False)
    _finalizer: Any = field(default=None, repr=False)

    def attach_store(self, path: Path, digest: str) -> None:
        """Own the temporary file that backs ``dataset``: it is removed by ``close``, or once
        neither this result nor any dataset or array read from the file is left (or at exit)."""
        self.store_path = Path(path)
        self.store_digest = digest
        # The file's lifetime follows xarray's file manager, which every lazily read array
        # holds: ``ds = simulate(cfg).dataset`` keeps working after the result is dropped.
        manager = getattr(getattr(self.dataset._close, "__self__", None), "_manager", None)
        self._finalizer = weakref.finalize(manager if manager is not None else self,
                                           _remove_store, self.store_path)

    def close(self) -> None:
        """Release the dataset's file (a lazily read run); the result's data go with it."""
        self.dataset.close()
        if self._finalizer is not None:
            self._finalizer()

    @property
    def is_valid(self) -> bool:
        """Neither a numerical failure nor a run that broke an invariant (its summary's
        ``invalid_reasons`` say which)."""
        return not self.is_numerical_failure and bool(self.summary.get("valid_result", False))

    @property
    def is_numerical_failure(self) -> bool:
        from .stopping import NUMERICAL_FAILURES

        return self.termination in NUMERICAL_FAILURES

    @classmethod
    def from_run(
        cls, cfg: Config, ds: xr.Dataset, termination: str, stats_arr: np.ndarray, t_end: float,
        y_end: np.ndarray, wall_time_s: float,
    ) -> Result:
        stats = {name: float(stats_arr[i]) for i, (name, _) in enumerate(L.STAT_FIELDS)}
        for i in L.FIRST_TIME_STATS:
            k = L.STAT_FIELDS[i][0]
            if stats[k] < 0.0:
                stats[k] = float("nan")
        for k in range(len(stations(cfg)), L.MAX_STATIONS):  # slots of stations it lacks
            for name in L.STATION_STATS:
                stats.pop(L.station_slot(name, k))
        stats["wall_time_s"] = float(wall_time_s)
        stats["t_reached_s"] = float(t_end)
        stats.pop("status")
        if stats.get("n_peaks_lost", 0.0) == 0.0:
            stats.pop("n_peaks_lost", None)  # kept (and the run invalid) only if it happened
        res = cls(cfg, ds, termination, stats)
        res.summary = base_summary(res, y_end)
        return res

    def __repr__(self) -> str:
        return (f"Result({self.config.case_name!r}, termination={self.termination!r}, "
                f"t={self.stats['t_reached_s']:.4g} s, samples={self.dataset.sizes['time']})")


def _remove_store(path: Path) -> None:
    if path.parent.name.startswith("rotordrop-"):  # the run's own temporary folder
        shutil.rmtree(path.parent, ignore_errors=True)
    else:
        path.unlink(missing_ok=True)


def radial_contact_time(ds, stats: dict[str, float]) -> float:
    """Time in radial contact at any AB: the union of the contact log's radial contacts (exact:
    their onsets and ends are located events). A run file without a contact log gives the
    integrator's count instead (the steps that end in contact, to a step per contact)."""
    if "contact_channel" not in ds:
        return float(stats["contact_time_s"])
    radial = [i for i, name in enumerate(L.CONTACT_CHANNELS) if name.startswith("radial")]
    ch = np.asarray(ds["contact_channel"].values)
    keep = np.isin(ch, radial)
    on = np.asarray(ds["contact_onset_time"].values)[keep]
    off = np.asarray(ds["contact_end_time"].values)[keep]
    off = np.where(np.isnan(off), stats["t_reached_s"], off)
    order = np.argsort(on, kind="stable")
    total, start, end = 0.0, None, None
    for a, b in zip(on[order], off[order], strict=True):
        if end is None or a > end:
            if end is not None:
                total += end - start
            start, end = a, b
        else:
            end = max(end, b)
    if end is not None:
        total += end - start
    return float(total)


def base_summary(res: Result, y_end: np.ndarray) -> dict[str, Any]:
    """The solver-level summary (issue: touchdown core); analysis adds the paper's metrics."""
    from .pack import state_index

    ds = res.dataset
    s = res.stats
    out: dict[str, Any] = {
        "termination": res.termination,
        "t_end_s": s["t_reached_s"],
        "first_radial_contact_s": s["first_radial_contact_s"],
        "first_axial_contact_s": s["first_axial_contact_s"],
        "max_normal_force_N": float(max(s["max_normal_force_N"],
                                        column_max(ds, "normal_force_peak"))),
        "max_radial_deflection_m": column_max(ds, "radial_deflection_peak"),
        "final_spin_speed_rad_s": float(y_end[state_index(res.config, "spin_speed")]),
        "final_inner_ring_speed_rad_s": float(y_end[state_index(res.config, "inner_ring_speed")]),
        "final_axial_position_m": float(y_end[state_index(res.config, "z")]),
        "n_radial_contacts": int(s["n_radial_contacts"]),
        "n_axial_contacts": int(s["n_axial_contacts"]),
        "contact_time_fraction": radial_contact_time(ds, s) / max(s["t_reached_s"], 1e-300),
        "validity_violation_time_fraction": s["invalid_time_s"] / max(s["t_reached_s"], 1e-300),
        "first_out_of_validity_s": s["first_out_of_validity_s"],
        "n_steps_accepted": int(s["n_steps_accepted"]),
        "n_steps_rejected": int(s["n_steps_rejected"]),
        "n_rhs_evaluations": int(s["n_rhs_evaluations"]),
        "n_events": int(s["n_events"]),
        "wall_time_s": s["wall_time_s"],
    }
    for st in stations(res.config):
        out.update({f"{st.name}_{k}": v for k, v in station_facts(res, st, y_end).items()})
    return out


def station_facts(res: Result, st: Station, y_end: np.ndarray) -> dict[str, Any]:
    """The solver's facts of one station: its contacts, its largest force and deflection, its
    first step out of its bearing model's range and its inner ring's final speed."""
    from .pack import state_index

    ds, s, k = res.dataset, res.stats, st.index
    fn_max = column_max(ds, "normal_force_peak", station=k)
    if k == 0:  # the solver's running maximum reads the first station's force
        fn_max = float(max(s["max_normal_force_N"], fn_max))
    return {
        "first_radial_contact_s": s[L.station_slot("first_radial_contact_s", k)],
        "n_radial_contacts": int(s[L.station_slot("n_radial_contacts", k)]),
        "max_normal_force_N": fn_max,
        "max_radial_deflection_m": column_max(ds, "radial_deflection_peak", station=k),
        "first_out_of_validity_s": s[L.station_slot("first_out_of_validity_s", k)],
        "final_inner_ring_speed_rad_s": float(
            y_end[state_index(res.config, L.station_slot("inner_ring_speed", k))]),
    }


def summary_json(summary: dict[str, Any]) -> str:
    def conv(v: Any) -> Any:
        if isinstance(v, float) and not np.isfinite(v):
            return None
        if isinstance(v, (list, tuple)):
            return [conv(x) for x in v]
        return v

    return json.dumps({k: conv(v) for k, v in summary.items()}, indent=2, sort_keys=True)
