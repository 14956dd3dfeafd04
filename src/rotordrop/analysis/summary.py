"""What the public API adds to the solver's result: the metrics of the paper and the checks
that make a run invalid (with the reasons)."""

from __future__ import annotations

from ..touchdown.result import Result
from .invariants import check_invariants
from .metrics import touchdown_metrics


def analyse_run(res: Result) -> None:
    """Fill ``res.summary`` with the metrics and the verdict of the invariants (in place)."""
    ds, cfg = res.dataset, res.config
    if ds.sizes["time"] > 1:
        res.summary.update(touchdown_metrics(ds, cfg, res.stats))
    reasons = list(res.summary.get("invalid_reasons", []))
    reasons += check_invariants(ds, cfg, res.summary, res.stats)
    res.summary["valid_result"] = not reasons
    res.summary["invalid_reasons"] = reasons
