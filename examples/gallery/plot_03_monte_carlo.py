"""
A Monte Carlo study in the band of mixed outcomes
=================================================

Between the c_Tf at which every drop whirls forward and the one at which every drop whirls
backward lies a band where the outcome depends on the state of the rotor at touchdown: the
unbalance's phase, a small offset of the journal. One drop there proves little; the question
is how likely backward whirl is. This example asks it on the calibrated machine
(``sun2021_calibrated``) with a small Monte Carlo study of random touchdowns at three values
of c_Tf, and answers with the probability of backward whirl, its exact confidence interval
and the spread of the first impacts' forces. It is for users who plan a study of this kind
and want to see what its table and figures hold before they scale it up.
"""

# %%
# The study
# ---------
#
# A Monte Carlo study is a sweep with random parameters: for each point of the grid,
# ``n_samples`` draws of every distribution in ``random`` (``uniform``, ``normal``,
# ``lognormal``). Each case draws from its own seeded stream, so its values depend on its
# index only, whichever worker runs it. Here: c_Tf = 0.3, 0.35 and 0.4, the band of the
# calibrated machine (docs/validation.md), four drops each, every drop with a random unbalance
# phase (uniform over a turn) and a random initial offset of the journal (normal, σ = 20 µm).
#
# The drops are cut at 0.6 s: the whirl verdict is taken over 0.45–0.5 s, and the first force
# window is [0, 0.5) s, so a drop's verdict and its first-window force are those of the full
# 20 s run. Twelve drops give only a coarse answer, as the intervals below show.

import math

import matplotlib
import matplotlib.pyplot as plt
import pandas as pd

import rotordrop as rd
from rotordrop.analysis import plots
from rotordrop.analysis.stats import backward_probability, clopper_pearson
from rotordrop.sweep import SweepSpec, sweep

matplotlib.use("Agg")  # no window when run as a script (sphinx-gallery does the same)

CTF = "auxiliary_bearing.friction_torque_coefficient"  # the study tables' key for c_Tf

base = rd.load_preset("sun2021_calibrated").with_overrides({"stop.t_end_s": 0.6})
spec = SweepSpec(
    grid={CTF: [0.3, 0.35, 0.4]},
    random={"machine.rotor.unbalance_phase_rad": f"uniform:0:{2.0 * math.pi}",
            "initial_state.x_m": "normal:0:20 um"},
    n_samples=4,
    seed=1,
)
print(f"{spec.n_cases} drops on {base.case_name}")

# %%
# Run the drops
# -------------
#
# The drops run one after another in this process (``executor="serial"``); for a study of
# hundreds of drops leave ``executor`` at its default, a local process pool with one worker
# per core, or give a Dask client. Without ``out_dir`` the table stays in memory.

result = sweep(base, spec, executor="serial")
print(result)
table = result.table

columns = {CTF: "c_Tf", "machine.rotor.unbalance_phase_rad": "phase [rad]",
           "initial_state.x_m": "x(0) [m]", "termination": "termination",
           "whirl_direction": "whirl", "whirl_kind": "kind",
           "max_normal_force_by_window_N[0]": "max F_n 0-0.5 s [N]", "status": "status"}
with pd.option_context("display.width", 140, "display.float_format", "{:.4g}".format):
    print(table[list(columns)].rename(columns=columns).to_string(index=False))

# %%
# The probability of backward whirl
# ---------------------------------
#
# :func:`rotordrop.analysis.stats.backward_probability` counts, per value of c_Tf, the valid
# drops n and those that whirl backward by the paper's criterion (a negative mean whirl speed
# over the check window: a backward rub or a dry whip), with the exact (Clopper–Pearson)
# interval of the proportion. A drop whose averaged whirl speed changes sign twice inside the
# check window is ``irregular``: it counts in n, not as backward. Invalid drops would be left
# out of n and counted apart.

p = backward_probability(table)
with pd.option_context("display.width", 140, "display.float_format", "{:.3g}".format):
    print(p.rename(columns={CTF: "c_Tf"})[["c_Tf", "n", "n_backward", "n_irregular", "n_dry_whip",
                                           "p_backward", "ci_low", "ci_high"]].to_string(index=False))

valid = table[table["status"] == "ok"]
k, n = int((valid["whirl_direction"] == "backward").sum()), len(valid)
low, high = clopper_pearson(k, n)
print(f"over the band: {k} of {n} drops backward, P(backward) = {k / n:.2f}, "
      f"95 % interval [{low:.2f}, {high:.2f}]")

# %%
# With four drops per point an interval spans most of [0, 1]: the study says that backward
# whirl is possible at 0.3, 0.35 and 0.4, not how likely it is. The validation study
# (``make validate``, docs/validation.md) draws 50 drops per point, with another perturbation
# of the touchdown (the unbalance by ±0.5 %, the offset by 5 µm, a lateral velocity of
# 1 mm/s): P(backward) = 0.12 [0.05, 0.24] at 0.3, 0.66 [0.51, 0.79] at 0.35 and
# 0.98 [0.89, 1.00] at 0.4. A random unbalance phase changes the touchdown by more than those
# small perturbations, so the counts here need not follow theirs.

fig, ax = plt.subplots(figsize=(7.0, 4.0), layout="constrained")
plots.plot_backward_probability(table, ax=ax)

# %%
# The forces of the first impacts
# -------------------------------
#
# :func:`~rotordrop.analysis.plots.plot_force_distribution` draws each value's distribution of
# the first window's maximum normal force over the drops, against the rated dynamic load C.
# In this band the first impacts of the calibrated machine come near C, and which drops pass
# it is a matter of the touchdown state as much as of c_Tf (docs/validation.md, claim 4a).

fig, ax = plt.subplots(figsize=(7.0, 4.0), layout="constrained")
plots.plot_force_distribution(table, ax=ax)

force = valid["max_normal_force_by_window_N[0]"]
rated = float(valid["rated_dynamic_load_N"].iloc[0])
print(f"first-window maximum normal force: median {force.median() / 1e3:.1f} kN, range "
      f"{force.min() / 1e3:.1f}–{force.max() / 1e3:.1f} kN; C = {rated / 1e3:.1f} kN, "
      f"{int((force > rated).sum())} of {len(force)} drops above it")
