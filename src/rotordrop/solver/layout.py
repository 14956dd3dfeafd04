"""The generic integrator's own tables: its statistics, solver settings, buffer pointers and
the contact log's columns. A model's tables (state, parameters, modes, observables, events and
its own statistics) live with the model; its statistics follow these (``N_SOLVER_STAT``)."""

from __future__ import annotations

import numpy as np

SOLVER_STAT_FIELDS: tuple[tuple[str, str], ...] = (
    ("n_steps_accepted", "accepted steps"),
    ("n_steps_rejected", "rejected steps"),
    ("n_rhs_evaluations", "right-hand-side evaluations"),
    ("n_events", "located events"),
    ("invalid_time_s", "time spent outside the bearing model's range"),
    ("contact_time_s", "time of the steps that end in radial contact (to a step per contact; "
                       "the contact log has the exact times)"),
    (
        "status",
        "0 running, 1 max_steps, 2 step underflow, 3 NaN, 4 force limit, 5 invalid, 6 output "
        "buffer overrun, 7 a state fell to its floor",
    ),
    ("max_normal_force_N", "largest normal force at any accepted step"),
    ("n_contact_repairs", "contact flags set from the geometry after a step (a missed crossing)"),
    ("n_grazing_contacts", "contact changes found inside a step whose ends agree (grazing)"),
    ("n_peaks_located", "peaks of the peak-hold channels located on the dense output"),
    ("n_slip_repairs", "friction interfaces switched after slipping against their direction"),
    ("n_peaks_lost", "located peaks that fell before the output still held (must stay 0)"),
)
N_SOLVER_STAT = len(SOLVER_STAT_FIELDS)
(
    ST_ACC, ST_REJ, ST_RHS, ST_EVENTS, ST_T_INVALID, ST_T_CONTACT, ST_STATUS, ST_FN_MAX, ST_REPAIRS,
    ST_GRAZING, ST_PEAKS, ST_SLIP_REPAIRS, ST_PEAKS_LOST,
) = range(N_SOLVER_STAT)

(
    STATUS_RUNNING, STATUS_MAX_STEPS, STATUS_UNDERFLOW, STATUS_NAN, STATUS_FORCE, STATUS_INVALID,
    STATUS_OUTPUT, STATUS_FLOOR,
) = range(8)

# The solver vector: step control, output rate, the stick velocity the events use, the number
# of error-controlled states (a prefix of the state), and the stop rules (apart from the
# physics: a model's parameter vector never holds them).
SOLVER_FIELDS: tuple[str, ...] = (
    "rtol",
    "h_max_free",
    "h_max_contact",
    "contact_fraction",
    "h_min",
    "max_steps",
    "output_dt",
    "stick_velocity",
    "n_error_states",
    "force_stop",
    "stop_out_of_validity",
    "floor_state",  # index of a state whose falling below floor_value ends the run (-1: none)
    "floor_value",
    # A second error-controlled range of the state, [tail_start, tail_end) (empty: none): the
    # states a case appends after a model's own quadratures (a flexible rotor's modes).
    "error_tail_start",
    "error_tail_end",
    "frame_factor",
)
N_SOLVER = len(SOLVER_FIELDS)
(
    SV_RTOL, SV_HMAX_FREE, SV_HMAX_CONTACT, SV_FRAC, SV_HMIN, SV_MAX_STEPS, SV_OUT_DT, SV_VSTICK,
    SV_N_ERR, SV_F_STOP, SV_STOP_INVALID, SV_FLOOR_STATE, SV_FLOOR, SV_ERR_TAIL0, SV_ERR_TAIL1,
    SV_FRAME,
) = range(N_SOLVER)

# The output buffers are bounded: the kernel writes samples into a buffer of fixed rows and
# returns to the driver, which moves the finished rows to the run's sink, before it is full.
# ``ptr`` holds the global index of the next sample, the global index of buffer row 0, the
# run's planned number of samples, the rows kept free for one step, and the same for the
# contact log.
N_PTR = 6
PTR_NEXT, PTR_BASE, PTR_TOTAL, PTR_RESERVE, PTR_LOG_NEXT, PTR_LOG_BASE = range(N_PTR)

# The contact log: one row per contact of a channel, with its onset, end, peak force, its time
# and the peak of the channel's secondary observable.
N_LOG = 6
LG_CH, LG_ON, LG_OFF, LG_PEAK, LG_T_PEAK, LG_QMAX = range(N_LOG)
# Per channel while the run goes: open flag, onset, peak force, its time, peak of the secondary
# observable, the log row of the channel's last closed contact (a peak located just behind a
# contact's end still belongs to it), and its onset count at the last look.
N_CSTATE = 7
CS_OPEN, CS_ON, CS_PEAK, CS_T_PEAK, CS_QMAX, CS_LAST_ROW, CS_COUNT = range(N_CSTATE)


def solver_vector(*, rtol: float, h_max_free: float, h_max_contact: float,
                  contact_fraction: float, h_min: float, max_steps: int, output_dt: float,
                  stick_velocity: float, n_error_states: int, force_stop: float,
                  stop_out_of_validity: bool, floor_state: int = -1,
                  floor_value: float = -np.inf, error_tail: tuple[int, int] = (0, 0),
                  frame_factor: float = 0.0):
    """The solver vector (``SV_*``) from its settings, by name. ``floor_state``: a state (the
    spin speed of a coast-down) whose falling below ``floor_value`` at a step's end ends the
    run. ``frame_factor``: each step is taken in coordinates rotating at this multiple of the
    rate of the model's frame angle (``Wiring.frame``); 0 takes them in the inertial frame."""
    v = np.zeros(N_SOLVER)
    v[SV_RTOL] = rtol
    v[SV_HMAX_FREE] = h_max_free
    v[SV_HMAX_CONTACT] = h_max_contact
    v[SV_FRAC] = contact_fraction
    v[SV_HMIN] = h_min
    v[SV_MAX_STEPS] = float(max_steps)
    v[SV_OUT_DT] = output_dt
    v[SV_VSTICK] = stick_velocity
    v[SV_N_ERR] = float(n_error_states)
    v[SV_F_STOP] = force_stop
    v[SV_STOP_INVALID] = 1.0 if stop_out_of_validity else 0.0
    v[SV_FLOOR_STATE] = float(floor_state)
    v[SV_FLOOR] = floor_value
    v[SV_ERR_TAIL0], v[SV_ERR_TAIL1] = float(error_tail[0]), float(error_tail[1])
    v[SV_FRAME] = frame_factor
    return v


def log_room(n_channel: int) -> int:
    """Log rows one step can write: per channel, an end, a zero-length contact and a beginning."""
    return 2 * n_channel + 2
