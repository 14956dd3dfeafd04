"""
A sweep over the ring friction torque coefficient
=================================================

The paper's main study varies c_Tf, the coefficient of the auxiliary bearing's ring friction
torque, and asks where the drop stops whirling forward. This example runs a small version of
that sweep (ten values from 0.1 to 2 on preset ``sun2021``) with the study machinery of
:mod:`rotordrop.sweep`, reads its results as a pandas table and draws the analogues of the
paper's Fig 3 and Fig 6. It is for users who want to vary a parameter over many drops from
Python, the way ``rotordrop sweep`` does on the command line.
"""

# %%
# The study
# ---------
#
# A :class:`rotordrop.sweep.SweepSpec` is a grid over any dotted key of the case (here the
# bearing's c_Tf) and, for a Monte Carlo study, random draws at each grid point
# (:doc:`plot_03_monte_carlo`). Its cases are expanded in a fixed order, and each case's id
# is a hash of its validated configuration, so a study folder can be resumed after an
# interruption.
#
# The runs are shortened to 2 s. A forward drop's transition ends within 0.5 s here and the
# whirl verdict is taken at 0.5 s, so the verdicts and T_t are those of the paper's 20 s runs;
# only the late force windows are cut, and the windows are set to [0, 0.5) and [0.5, 2) s to
# match. The full 40-value sweep with 20 s runs takes about 3 s on two cores, summaries only
# (README, *Speed*).

import tempfile

import matplotlib
import matplotlib.pyplot as plt
import pandas as pd

import rotordrop as rd
from rotordrop.analysis import plots
from rotordrop.sweep import SweepSpec, load_sweep_table, sweep

matplotlib.use("Agg")  # no window when run as a script (sphinx-gallery does the same)

# The key the study tables and figures use for c_Tf (a case of at most two stations also
# takes it in Python and on the command line).
CTF = "auxiliary_bearing.friction_torque_coefficient"

base = rd.load_preset("sun2021").with_overrides(
    {"stop.t_end_s": 2.0, "analysis.force_windows_s": [[0.0, 0.5], [0.5, 2.0]]})
spec = SweepSpec(grid={CTF: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 1.0, 1.5, 2.0]})
print(f"{spec.n_cases} cases on {base.case_name}")

# %%
# Run it
# ------
#
# :func:`rotordrop.sweep.sweep` runs every case and returns the table with the counts.
# ``executor=None`` (the default) uses a local process pool with one worker per core, and
# ``workers=`` sets their number; a Dask client or a scheduler's address runs the same study
# on a cluster. Here the cases run one after another in this process (``"serial"``): they take
# a fraction of a second each, so a pool would save little, and a serial study runs anywhere,
# under sphinx-gallery too.
#
# With ``out_dir`` every finished case is written as it finishes, and ``summary.parquet`` at
# the end; ``write_runs=False`` keeps the rows without a run file per case. The folder here is
# a temporary one.

with tempfile.TemporaryDirectory() as folder:
    result = sweep(base, spec, executor="serial", out_dir=folder, write_runs=False)
    print(result)
    table = load_sweep_table(folder)  # what a later session reads back, with its metadata

# %%
# The table
# ---------
#
# One row per case: the swept value, its status, and every summary metric (list metrics
# spread over ``key[i]`` columns, one per force window). ``status`` is ``ok`` for a valid
# result; a case that failed numerically or broke an invariant is recorded too, and left out
# of every probability.

columns = {
    CTF: "c_Tf",
    "termination": "termination",
    "whirl_direction": "whirl",
    "whirl_kind": "kind",
    "transition_time_s": "T_t [s]",
    "max_normal_force_by_window_N[0]": "max F_n 0-0.5 s [N]",
    "max_normal_force_by_window_N[1]": "max F_n 0.5-2 s [N]",
    "first_out_of_validity_s": "out of range from [s]",
    "status": "status",
}
view = table.sort_values(CTF)[list(columns)].rename(columns=columns)
with pd.option_context("display.width", 140, "display.float_format", "{:.4g}".format):
    print(view.to_string(index=False))

forward = view[view["whirl"] == "forward"]["c_Tf"]
backward = view[view["whirl"] == "backward"]["c_Tf"]
print(f"forward up to c_Tf = {forward.max():g}, backward from c_Tf = {backward.min():g}")

# %%
# On ``sun2021`` every drop up to 0.4 whirls forward, the drop at 0.5 whirls backward, the one
# at 0.6 forward again (its transition takes 0.49 s, and it runs its 2 s), and from 0.8 on
# they all whirl backward: first as a bouncing backward rub with the ring still turning, then,
# at 1.5 and 2, as a dry whip with the ring braked, whose forces of several MN lie far outside
# the bearing model's range (the column "out of range from [s]" says from when). The
# first-window maximum of the forward and backward-rub drops stays at 9.5 kN (10.7 and
# 12.7 kN at 0.5 and 0.6): the first impacts happen before the ring torque has had time to
# matter.
#
# The edges between 0.4 and 0.8 belong to this one touchdown state. Between forward and
# backward whirl lies a band where the outcome turns on the state at touchdown: over eight
# perturbed touchdowns, ``sun2021`` whirls backward from c_Tf = 0.507 on (docs/estimate.md).
# :doc:`plot_03_monte_carlo` asks that question with random touchdowns.

# %%
# Whirl speed and force against c_Tf
# ----------------------------------
#
# :func:`~rotordrop.analysis.plots.plot_whirl_by` draws the whirl speed over the whole drop
# (All) and after the transition (Steady), with each run's final whirl marked by its
# direction (the paper's Fig 3). :func:`~rotordrop.analysis.plots.plot_max_force_by` draws the
# maximum normal force of each window against the rated dynamic load C (Fig 6). Both take
# ``by=`` any swept key.

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.4), layout="constrained")
plots.plot_whirl_by(table, ax=ax1)
plots.plot_max_force_by(table, ax=ax2)
