"""Termination names (the backward-whirl stop rule itself is :mod:`.whirl`)."""

from __future__ import annotations

from ..models.common import layout as L

TERMINATION_BY_STATUS = {
    L.STATUS_MAX_STEPS: "max_steps",
    L.STATUS_UNDERFLOW: "step_size_underflow",
    L.STATUS_NAN: "numerical_failure",
    L.STATUS_FORCE: "force_limit",
    L.STATUS_INVALID: "out_of_validity",
    L.STATUS_OUTPUT: "output_overrun",
}
# output_overrun is a defect of the driver (a sample with no room in its buffer), never hidden.
NUMERICAL_FAILURES = ("max_steps", "step_size_underflow", "numerical_failure", "output_overrun")
