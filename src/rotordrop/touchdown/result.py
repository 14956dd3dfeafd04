"""The result of one touchdown: an xarray Dataset plus termination, statistics and summary."""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import xarray as xr

from .._version import __version__
from ..config import Config
from . import layout as L


def build_dataset(
    cfg: Config, t: np.ndarray, ys: np.ndarray, obs: np.ndarray, modes: np.ndarray,
    peaks: np.ndarray,
) -> xr.Dataset:
    """Dataset on a ``time`` coordinate, CF ``units``/``long_name`` on every variable."""
    from . import layout_b as LB
    from .rhs_b import ab_offset

    model_b = cfg.model == "B"
    lower = model_b and cfg.lower_bearing.enabled
    states = LB.STATE_FIELDS_B if model_b else L.STATE_FIELDS
    mode_table = LB.MODE_FIELDS_B if model_b else L.MODE_FIELDS
    data: dict[str, Any] = {}
    for j, (name, unit, long) in enumerate(states):
        if name.endswith("_lower") and not lower:
            continue
        data[name] = ("time", ys[:, j].copy(), {"units": unit, "long_name": long})
    if model_b:
        # The AB points, so that every metric and figure reads model B as it reads model A.
        r = cfg.rotor
        for suffix, h in (("", r.bearing_distance_m),
                          ("_lower", -(r.lower_bearing_distance_m or r.bearing_distance_m))):
            if suffix and not lower:
                continue
            where = "upper" if not suffix else "lower"
            xk, yk = ab_offset(ys[:, LB.B_X0], ys[:, LB.B_Y0], ys[:, LB.B_PX], ys[:, LB.B_PY], h)
            data["x" + suffix] = ("time", xk,
                                  {"units": "m", "long_name": f"{where} AB-plane rotor position, x"})
            data["y" + suffix] = ("time", yk,
                                  {"units": "m", "long_name": f"{where} AB-plane rotor position, y"})
    for j, (name, unit, long) in enumerate(L.OBS_FIELDS):
        if name.startswith("margin_") or name in L.INTERNAL_OBS:
            continue
        if name in L.LOWER_OBS and not lower:
            continue
        data[name] = ("time", obs[:, j].copy(), {"units": unit, "long_name": long})
    for j, (name, unit, long) in enumerate(mode_table):
        if name.endswith("_lower") and not lower:
            continue
        data[name] = ("time", modes[:, j].astype(np.int8), {"units": unit, "long_name": long})
    for j, (name, unit, long) in enumerate(L.PEAK_FIELDS):
        if name.removesuffix("_peak") in L.LOWER_OBS and not lower:
            continue
        data[name] = ("time", peaks[:, j].copy(), {"units": unit, "long_name": long})
    ds = xr.Dataset(
        data,
        coords={"time": ("time", t, {"units": "s", "long_name": "time since the drop"})},
        attrs={
            "Conventions": "CF-1.10",
            "title": f"rotordrop touchdown: {cfg.parameter_set}",
            "source": f"rotordrop {__version__}",
            "parameter_set": cfg.parameter_set,
            "model": cfg.model,
        },
    )
    return ds


@dataclass
class Result:
    """One touchdown run. ``termination`` is a value: ``completed``, ``backward_whirl``, …"""

    config: Config
    dataset: xr.Dataset
    termination: str
    stats: dict[str, float]
    summary: dict[str, Any] = field(default_factory=dict)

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
        for k in ("first_radial_contact_s", "first_axial_contact_s", "first_radial_contact_lower_s",
                  "first_out_of_validity_s", "first_out_of_validity_lower_s"):
            if stats[k] < 0.0:
                stats[k] = float("nan")
        if not (cfg.model == "B" and cfg.lower_bearing.enabled):
            stats.pop("n_radial_contacts_lower")
            stats.pop("first_radial_contact_lower_s")
            stats.pop("first_out_of_validity_lower_s")
        stats["wall_time_s"] = float(wall_time_s)
        stats["t_reached_s"] = float(t_end)
        stats.pop("status")
        res = cls(cfg, ds, termination, stats)
        res.summary = base_summary(res, y_end)
        return res

    def __repr__(self) -> str:
        return (f"Result({self.config.parameter_set!r}, termination={self.termination!r}, "
                f"t={self.stats['t_reached_s']:.4g} s, samples={self.dataset.sizes['time']})")


def base_summary(res: Result, y_end: np.ndarray) -> dict[str, Any]:
    from .pack import state_index

    """The solver-level summary (issue: touchdown core); analysis adds the paper's metrics."""
    ds = res.dataset
    s = res.stats
    fn_peak = ds["normal_force_peak"].values
    dr_peak = ds["radial_deflection_peak"].values
    out: dict[str, Any] = {
        "termination": res.termination,
        "t_end_s": s["t_reached_s"],
        "first_radial_contact_s": s["first_radial_contact_s"],
        "first_axial_contact_s": s["first_axial_contact_s"],
        "max_normal_force_N": float(max(s["max_normal_force_N"], fn_peak.max(initial=0.0))),
        "max_radial_deflection_m": float(dr_peak.max(initial=0.0)),
        "final_spin_speed_rad_s": float(y_end[state_index(res.config, "spin_speed")]),
        "final_inner_ring_speed_rad_s": float(y_end[state_index(res.config, "inner_ring_speed")]),
        "final_axial_position_m": float(y_end[state_index(res.config, "z")]),
        "n_radial_contacts": int(s["n_radial_contacts"]),
        "n_axial_contacts": int(s["n_axial_contacts"]),
        "contact_time_fraction": s["contact_time_s"] / max(s["t_reached_s"], 1e-300),
        "validity_violation_time_fraction": s["invalid_time_s"] / max(s["t_reached_s"], 1e-300),
        "first_out_of_validity_s": s["first_out_of_validity_s"],
        "n_steps_accepted": int(s["n_steps_accepted"]),
        "n_steps_rejected": int(s["n_steps_rejected"]),
        "n_rhs_evaluations": int(s["n_rhs_evaluations"]),
        "n_events": int(s["n_events"]),
        "wall_time_s": s["wall_time_s"],
    }
    if "first_out_of_validity_lower_s" in s:
        out["lower_first_out_of_validity_s"] = s["first_out_of_validity_lower_s"]
    return out


def summary_json(summary: dict[str, Any]) -> str:
    def conv(v: Any) -> Any:
        if isinstance(v, float) and not np.isfinite(v):
            return None
        if isinstance(v, (list, tuple)):
            return [conv(x) for x in v]
        return v

    return json.dumps({k: conv(v) for k, v in summary.items()}, indent=2, sort_keys=True)
