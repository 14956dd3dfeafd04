"""
A horizontal machine loses its AMBs and drops into damped mounts
================================================================

A horizontal rotor (sun2021_b's 240 kg rotor and bearings, model ``rigid_5dof``) turns on its
active magnetic bearings when they lose power: their force decays, the rotor falls onto the
bottom of its two auxiliary bearings, and each of those sits in a mount, its outer ring and
housing on a radial spring-damper. The case is ``examples/horizontal_power_loss.toml``. The
example shows the fall from levitation, the journals' orbits inside the bearings, and the
force the mounts pass to the machine's frame: the numbers a designer of the mounts needs.
"""

# %%
# The case
# --------
#
# The case file starts from preset ``sun2021_b`` and turns the machine horizontal (gravity
# along −y, the spin axis z). Its ``[machine.amb]`` table starts the rotor levitated on the
# closed-form unbalance orbit of its two AMB planes, which fail at 20 ms with a 5 ms decay of
# their force. Both auxiliary bearings are mounted on 4 kg housings on 5 MN/m and
# 3000 N s/m; the lower one has a radial play of 20 µm in its mount. A windage and a constant
# loss run the spin down, and the file's run ends when the spin has fallen to 3000 r/min.
#
# That coast-down lasts about 30 s of simulated time. Here the run is cut to 0.3 s, the
# power loss, the fall and the first 0.27 s of rubbing, and the output is sampled at 10 kHz
# instead of the file's 1 kHz, so that the impacts show in the figures; how to run the full
# coast-down is said below.

from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt

import rotordrop as rd
from rotordrop.analysis import plots
from rotordrop.analysis.summary import validity_warnings

matplotlib.use("Agg")  # no window when run as a script (sphinx-gallery does the same)

# sphinx-gallery runs an example in its own folder, examples/gallery/; the case files lie in
# the folder above (the second entry lets the script run from the repository's root too).
EXAMPLES = next(p for p in (Path(".."), Path("examples"))
                if (p / "horizontal_power_loss.toml").is_file())

cfg = rd.load_config(EXAMPLES / "horizontal_power_loss.toml",
                     overrides={"stop.t_end_s": 0.3, "output.rate_hz": 10_000})
amb = cfg.machine.amb
print(f"case {cfg.case_name}: model {cfg.model}, {cfg.machine.rotor.mass_kg:g} kg, gravity "
      f"along {cfg.machine.gravity_direction}")
print(f"AMBs fail at {amb.failure_time_s * 1e3:g} ms, their force decays in "
      f"{amb.decay_time_s * 1e3:g} ms")
for st in cfg.machine.resolved_stations():
    s = st.support
    print(f"  {st.name} AB at {st.height_m:+.2f} m: clearance {st.radial_clearance_m * 1e3:.3g} mm, "
          f"mount {s.mass_kg:g} kg on {s.radial_stiffness_N_per_m / 1e6:g} MN/m and "
          f"{s.radial_damping_N_s_per_m:g} N s/m, play {s.radial_gap_m * 1e6:.3g} µm")

# %%
# Run the drop
# ------------

res = rd.simulate(cfg)
s = res.summary
print(f"termination {res.termination} at {s['t_end_s']:.3g} s, valid_result {s['valid_result']}")
print(f"the rotor falls for {s['fall_time_s'] * 1e3:.2f} ms after the AMBs fail")
for name in ("upper", "lower"):
    print(f"  {name} AB: first contact at {s[f'{name}_first_radial_contact_s'] * 1e3:.2f} ms, "
          f"{s[f'{name}_n_radial_contacts']} contacts, max normal force "
          f"{s[f'{name}_max_normal_force_N'] / 1e3:.3g} kN, max support force "
          f"{s[f'{name}_max_support_force_N'] / 1e3:.3g} kN, mount displaced by up to "
          f"{s[f'{name}_max_support_displacement_m'] * 1e3:.3g} mm, whirl "
          f"{s[f'{name}_whirl_direction']}")
print(f"energy dissipated in the mounts' dampers: {s['energy_support_damping_J']:.3g} J, "
      f"in rubbing at the journals: {s['energy_cylinder_friction_J']:.3g} J")
for line in validity_warnings(s, cfg):  # none here: the bearing model is never left
    print(line)

# %%
# The rotor comes down about 9 ms after the failure, lands on the bottom of both bearings
# within a millisecond of each other, and then stays in contact for most of the run: a few
# long contacts rather than a train of impacts. What it bounces on is the mounts. Each
# carries about 1.2 kN, half the rotor's weight, on 5 MN/m, so it sinks by about a quarter
# of a millimetre at rest and by twice that in the first bounce, and the rotor rides on them
# at about 30 Hz (√(k/m)/2π with some 120 kg on each). The largest contact force, 2.5 kN, is a
# few per cent of the bearing's rated dynamic load, and the mounts pass at most 2.7 kN to
# the frame. The whirl is ``irregular``: the rotor rocks in the bottom of its bearings
# rather than going round them (docs/model.md §2).
#
# The case file itself runs the whole coast-down, until its stop rule ends it at 3000 r/min
# (about half a minute of simulated time, some seconds of computing):
# ``rotordrop simulate examples/horizontal_power_loss.toml -o out/hpl.nc``, then
# ``rotordrop report out/hpl.nc -o out/hpl.html`` for its figures and verdict.

# %%
# The fall and the orbits
# -----------------------
#
# The journals' vertical positions show the levitated start, the fall after the power loss
# and the settling onto the bottom of the bearings; the housings move with them in their
# mounts. :func:`~rotordrop.analysis.plots.plot_orbit` draws each journal's orbit relative to
# its bearing's centre, which moves with its mount, over the first and the last 0.05 s.

ds = res.dataset
t_ms = ds["time"] * 1e3
fig, ax = plt.subplots(figsize=(7.5, 4.0), layout="constrained")
for k, name in enumerate(ds["station"].values):
    ax.plot(t_ms, ds["y"].isel(station=k) * 1e3, lw=0.9, color=f"C{k}",
            label=f"journal at the {name} AB")
    ax.plot(t_ms, ds["support_y"].isel(station=k) * 1e3, lw=0.9, ls="--", color=f"C{k}",
            label=f"{name} AB's housing")
ax.axvline(amb.failure_time_s * 1e3, color="0.5", lw=0.8, label="AMBs fail")
ax.set(xlim=(0.0, 100.0), xlabel="time [ms]", ylabel="vertical position y [mm]",
       title="the fall from levitation (first 100 ms)")
ax.legend(fontsize=7)

plots.plot_orbit(res)

# %%
# The contact and support forces
# ------------------------------
#
# :func:`~rotordrop.analysis.plots.plot_normal_force` draws the contact force of both
# auxiliary bearings. Below it, the force each mount's spring and damper pass to the frame
# (the run's ``support_force`` channel): it swings about each bearing's share of the weight
# as the rotor bounces on the mounts; the dampers shrink the bounce over the first tenths of
# a second, and a smaller, faster swing of the rocking stays.

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.0, 6.5), sharex=True, layout="constrained")
plots.plot_normal_force(res, ax=ax1, rated=False)
weight_share = 0.5 * cfg.machine.rotor.mass_kg * cfg.machine.gravity_m_s2
for k, name in enumerate(ds["station"].values):
    ax2.plot(ds["time"], ds["support_force"].isel(station=k) / 1e3, lw=0.7,
             label=f"{name} AB's mount")
ax2.axhline(weight_share / 1e3, color="k", ls=":", lw=0.8, label="half the rotor's weight")
ax2.set(xlabel="time [s]", ylabel="support force [kN]", title="force passed to the frame")
ax2.legend(fontsize=7)

res.close()
