"""Summaries as table rows: one row per run, list metrics spread over indexed columns.

The same flattening serves the study figures here and the sweep's ``summary.parquet``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import pandas as pd

from .stats import CTF

# Metrics that are lists of per-window values; their windows go to the table's metadata.
WINDOWED_KEYS = (
    "max_normal_force_by_window_N",
    "max_tangential_force_by_window_N",
    "max_axial_force_by_window_N",
    "max_normal_force_over_C_by_window",
)


def summary_row(summary: Mapping[str, Any]) -> dict[str, Any]:
    """Flat scalar row of a summary: ``key[i]`` for list entries; ``force_windows_s`` dropped."""
    row: dict[str, Any] = {}
    for k, v in summary.items():
        if k == "force_windows_s":
            continue
        if isinstance(v, (list, tuple)):
            for i, x in enumerate(v):
                row[f"{k}[{i}]"] = x
        else:
            row[k] = v
    return row


def study_frame(runs: Any, by: str = CTF) -> pd.DataFrame:
    """A DataFrame with a column for the swept key ``by`` (a dotted case key; c_Tf by default)
    and every summary metric, from Results or a study table (which has its swept keys already).
    """
    if isinstance(runs, pd.DataFrame):
        if by not in runs:
            raise KeyError(f"the study table has no column {by!r}: it was not swept")
        return runs.copy()
    rows = []
    windows = None
    for r in runs:
        row = summary_row(r.summary)
        row[by] = config_value(r.config, by)
        rows.append(row)
        windows = windows or r.summary.get("force_windows_s")
    df = pd.DataFrame(rows)
    df.attrs["force_windows_s"] = windows or []
    return df


def config_value(cfg: Any, key: str) -> Any:
    """The value of a dotted key of either schema in a configuration."""
    from ..overrides import config_value as value_at

    return value_at(cfg, key)
