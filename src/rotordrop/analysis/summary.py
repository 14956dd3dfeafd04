"""What the public API adds to the solver's result: the metrics of the paper and the checks
that make a run invalid (with the reasons)."""

from __future__ import annotations

import math
from typing import Any

from ..config import Config, stations
from ..touchdown.result import Result
from .invariants import check_invariants
from .metrics import touchdown_metrics
from .verdict import judge


def analyse_run(res: Result) -> None:
    """Fill ``res.summary`` with the metrics and the verdict of the invariants (in place)."""
    ds, cfg = res.dataset, res.config
    if ds.sizes["time"] > 1:
        res.summary.update(touchdown_metrics(ds, cfg, res.stats))
    reasons = list(res.summary.get("invalid_reasons", []))
    reasons += check_invariants(ds, cfg, res.summary, res.stats)
    res.summary["valid_result"] = not reasons
    res.summary["invalid_reasons"] = reasons
    res.summary.update(judge(res.summary, cfg, res.termination))


def out_of_validity(summary: dict[str, Any], cfg: Config) -> list[tuple[str, float]]:
    """(which auxiliary bearing, the time it left its model's range) of every station that did,
    for the summary's, the CLI's and the report's warnings."""
    sts = stations(cfg)
    out = []
    for st in sts:
        t = summary.get(f"{st.name}_first_out_of_validity_s")
        if t is None and st.index == 0:  # a summary written before the stations' keys
            t = summary.get("first_out_of_validity_s")
        if isinstance(t, float) and math.isfinite(t):
            out.append(("the auxiliary bearing" if len(sts) == 1
                        else f"the {st.name} auxiliary bearing", t))
    return out


def validity_warnings(summary: dict[str, Any], cfg: Config) -> list[str]:
    """One warning line per station whose clearance grew shut and per auxiliary bearing whose
    model was left during the run, with the time it began: the lines the command line prints
    after a run (and a script may print the same)."""
    shut = [f"warning: the {st.name} station's clearance grew shut at t = "
            f"{summary[f'{st.name}_clearance_closed_s']:.4g} s (thermal growth: the journal "
            "seizes in its bore, which no contact model here describes)"
            for st in stations(cfg)
            if math.isfinite(summary.get(f"{st.name}_clearance_closed_s", math.nan))]
    return shut + [f"warning: {name} left its model's range at t = {t:.4g} s (a rolling element's load "
            "above its validity contact stress, deflection beyond its geometry, or a clearance grown shut by "
            "heat); results from then "
            "on are extrapolations, not predictions" for name, t in out_of_validity(summary, cfg)]


def shown_summary(summary: dict[str, Any], cfg: Config) -> dict[str, Any]:
    """The summary as tables show it: a machine of one station shows its metrics once, under
    the bare keys (the summary itself keeps them under the station's name too)."""
    sts = stations(cfg)
    if len(sts) > 1:
        return dict(summary)
    prefix = f"{sts[0].name}_"
    return {k: v for k, v in summary.items()
            if not (k.startswith(prefix) and k[len(prefix):] in summary)}
