"""Touchdown analysis: the paper's metrics, figures and the drop report."""

from .metrics import touchdown_metrics, windowed_maxima
from .whirl import classify_whirl, filtered_whirl_speed, transition_time_paper, transition_time_sliding

__all__ = [
    "classify_whirl", "filtered_whirl_speed", "touchdown_metrics", "transition_time_paper",
    "transition_time_sliding", "windowed_maxima",
]
