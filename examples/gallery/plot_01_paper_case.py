"""
The paper's case: forward whirl and dry whip
============================================

The vertical rotor of Sun et al. (2021) (preset ``sun2021``, model ``rigid_3dof``) is dropped
onto its auxiliary bearing twice: with a ring friction torque coefficient c_Tf = 0.1, where
it ends up rolling round the bearing in forward whirl, and with c_Tf = 2, where the ring
torque brakes the inner ring and the rotor runs into a backward dry whip. This is the place to
start for anyone new to rotordrop's Python interface: one drop is one call, its judgement is a
flat summary, and every figure of a run is one function of ``rotordrop.analysis.plots``.
"""

# %%
# The two cases
# -------------
#
# A case is a validated :class:`rotordrop.Config`. The preset holds the paper's machine;
# ``with_overrides`` changes any field by its dotted key and validates the result again, so a
# mistyped key or a value out of range is refused before anything runs.
#
# The paper runs a forward drop for 20 s. Here the c_Tf = 0.1 drop is cut to 3 s: the
# transition to forward whirl is over by 0.2 s, and the whirl verdict is taken at 0.5 s, so
# 3 s show everything but the slow spin-down. With the paper's windows [0, 0.5), [0.5, 5)
# and [5, 20] s the last two would be cut or empty, so the force windows are set to [0, 0.5)
# and [0.5, 3) s. The c_Tf = 2 drop keeps its 20 s end time: the paper's stop rule ends it at
# the whirl check, 0.5 s, once its whirl is backward.

import matplotlib
import matplotlib.pyplot as plt

import rotordrop as rd
from rotordrop.analysis import plots
from rotordrop.analysis.summary import validity_warnings

matplotlib.use("Agg")  # no window when run as a script (sphinx-gallery does the same)

CTF = "machine.stations.upper.bearing.friction_torque_coefficient"
SHORT = {"stop.t_end_s": 3.0, "analysis.force_windows_s": [[0.0, 0.5], [0.5, 3.0]]}

base = rd.load_preset("sun2021")
forward_case = base.with_overrides({CTF: 0.1, **SHORT})
whip_case = base.with_overrides({CTF: 2.0, "analysis.force_windows_s": SHORT["analysis.force_windows_s"]})
print(f"machine: {base.case_name}, model {base.model}, drop at "
      f"{base.initial_state.spin_speed_rad_s:.1f} rad/s")

# %%
# Run both drops
# --------------
#
# :func:`rotordrop.simulate` integrates the drop and then analyses it. How a run ended is a
# value, ``termination``, and not an exception: ``completed`` for a run that reached its end
# time, ``backward_whirl`` for one the stop rule ended. The first call in a process loads the
# compiled kernels from numba's on-disk cache (a few seconds); the runs themselves take well
# under a second.

forward = rd.simulate(forward_case)
whip = rd.simulate(whip_case)

# %%
# What the summaries say
# ----------------------
#
# The summary is a flat dictionary of the paper's metrics and of the checks made after the
# run. ``whirl_direction`` is the paper's criterion, the sign of the mean whirl speed over
# the check window 0.45–0.5 s; ``whirl_kind`` tells a bouncing backward rub from a dry whip.
# ``transition_time_s`` is the paper's T_t (forward runs only). ``valid_result`` says whether
# every invariant held (energy balance, contact state against geometry, signs of the
# dissipation). Whether the bearing model stayed within its range is a separate question:
# :func:`rotordrop.analysis.summary.validity_warnings` says of each auxiliary bearing that left it,
# with the time it did.


def describe(res):
    """Print the numbers of one drop that the paper discusses."""
    s = res.summary
    ctf = res.config.machine.stations[0].bearing.friction_torque_coefficient
    print(f"c_Tf = {ctf:g}: termination {res.termination} at t = {s['t_end_s']:.3g} s")
    print(f"  whirl: {s['whirl_direction']} ({s['whirl_kind']}), "
          f"transition time T_t = {s['transition_time_s']:.4g} s")
    windows = s["force_windows_s"]
    for (a, b), f in zip(windows, s["max_normal_force_by_window_N"], strict=True):
        print(f"  max normal force in [{a:g}, {b:g}) s: {f / 1e3:.4g} kN")
    print(f"  max normal force {s['max_normal_force_N'] / 1e3:.4g} kN "
          f"({s['max_normal_force_over_C']:.3g} x the rated dynamic load C), "
          f"max AB deflection {s['max_radial_deflection_m'] * 1e3:.3g} mm")
    print(f"  valid_result: {s['valid_result']} {s['invalid_reasons'] or ''}")
    for line in validity_warnings(s, res.config):  # what `rotordrop simulate` prints
        print(" ", line)


describe(forward)
describe(whip)

# %%
# Over the full 20 s the forward drop gives the same transition time (T_t ≈ 0.15 s) and the
# same first-window maximum, 9.5 kN; after the first impacts its force settles at ≈ 0.48 kN,
# the centrifugal load of the synchronous whirl (README, ``make demo``). The dry whip reaches
# ≈ 8.8 MN and a 1.7 mm deflection of the bearing by 0.5 s, far outside what a ball bearing
# carries: the run is valid as a solution of the model's equations, but the warning above
# says that from about 0.19 s on its forces are extrapolations of the bearing model.

# %%
# The orbit
# ---------
#
# :func:`~rotordrop.analysis.plots.plot_orbit` draws the journal's path in the plane of the
# auxiliary bearing (the paper's Fig 4) over the first and the last 0.05 s, with the clearance
# circle. In forward whirl the journal rolls round just outside the clearance; in the dry whip
# it is driven far into the bearing.

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10.0, 5.0), layout="constrained")
plots.plot_orbit(forward, ax=ax1)
plots.plot_orbit(whip, ax=ax2)

# %%
# The normal force
# ----------------
#
# :func:`~rotordrop.analysis.plots.plot_normal_force` draws the normal force on a log scale
# (the paper's Fig 5) with the bearing's ratings C and C0; the intervals in which the bearing
# model is out of its range are shaded.

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.0, 6.5), layout="constrained")
plots.plot_normal_force(forward, ax=ax1)
plots.plot_normal_force(whip, ax=ax2)

# %%
# The whirl
# ---------
#
# :func:`~rotordrop.analysis.plots.plot_whirl` draws the whirl speed (averaged over one spin
# period), the spin speed and the inner ring's speed. At c_Tf = 0.1 the whirl climbs to the
# spin speed and the ring turns with the journal (T_t is marked); at c_Tf = 2 the ring is
# braked to rest and the whirl speed goes strongly negative.

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.0, 6.5), layout="constrained")
plots.plot_whirl(forward, ax=ax1)
plots.plot_whirl(whip, ax=ax2)

# %%
# The two drops side by side
# --------------------------
#
# The study figures take a list of runs as well as a study table:
# :func:`~rotordrop.analysis.plots.plot_whirl_by` (the paper's Fig 3) and
# :func:`~rotordrop.analysis.plots.plot_max_force_by` (Fig 6) against c_Tf. With two runs
# they are a comparison; :doc:`plot_02_sweep` draws them over a sweep.

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.2), layout="constrained")
plots.plot_whirl_by([forward, whip], ax=ax1)
plots.plot_max_force_by([forward, whip], ax=ax2)

for res in (forward, whip):
    res.close()  # releases the samples (a long run may keep them in a temporary file)
