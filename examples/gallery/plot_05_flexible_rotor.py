"""
A flexible rotor: its modes, its bending and its contact forces
===============================================================

A long rotor running close to a bending critical speed does not drop like a rigid body. Preset
``sun2021_flexible`` (model ``flexible``) is sun2021_b's 240 kg, 1.5 m rotor built as a
100 mm steel shaft with two disks: the same mass, inertias, stations and unbalance, with the
shaft's bending added through a Craig–Bampton reduction of its finite elements
(docs/model.md §13). The example looks at the reduced shaft's modes and critical speeds, drops
the rotor, and reads the deflection and bending metrics and the contact forces of the run. It
is for users who want to know when the rigid models stop being enough.
"""

# %%
# The shaft and its reduction
# ---------------------------
#
# The preset names its finite elements in ``machine.rotor.finite_elements``;
# :func:`rotordrop.fe.load` returns them as an :class:`~rotordrop.fe.FERotor` (the matrices
# ship with the package, so ROSS is not needed). Each station sits at a node, at its height
# above the centre of mass. :func:`rotordrop.fe.craig_bampton` reduces the lateral motion to
# the two stations' journal points x, y and the lowest fixed-interface modes (the shaft's
# modes with both journal points held), the coordinates the touchdown model integrates.

import matplotlib
import matplotlib.pyplot as plt
import numpy as np
from scipy.linalg import eigh

import rotordrop as rd
from rotordrop import fe
from rotordrop.analysis import plots
from rotordrop.analysis.shaft import node_displacements

matplotlib.use("Agg")  # no window when run as a script (sphinx-gallery does the same)

cfg0 = rd.load_preset("sun2021_flexible")
rotor = fe.load(cfg0.machine.rotor.finite_elements)
# each node's height above the centre of mass (rounded, so that the middle node prints as 0)
z = np.round(rotor.nodes_m - rotor.center_of_mass_m, 9) + 0.0
station_nodes = [int(np.argmin(np.abs(z - st.height_m))) for st in cfg0.machine.stations]
reduced = fe.craig_bampton(rotor, station_nodes, cfg0.machine.rotor.n_modes)
print(f"{rotor.n_nodes} nodes over {z[-1] - z[0]:.2f} m, {rotor.mass_kg:.0f} kg; stations at "
      f"nodes {station_nodes} ({', '.join(f'{z[k]:+.2f} m' for k in station_nodes)})")
print(f"{cfg0.machine.rotor.n_modes} fixed-interface modes, the lowest pairs at "
      f"{', '.join(f'{f:.1f}' for f in reduced.fixed_interface_hz[:6:2])} Hz, the highest at "
      f"{reduced.fixed_interface_hz[-1]:.0f} Hz")

# %%
# Critical speeds
# ---------------
#
# :func:`rotordrop.fe.critical_speeds_hz` gives the speeds at which a forward whirl frequency
# equals the spin, free or with a linear spring at each station. Between impacts the journals
# are free and the first crossing lies far above the running speed; held at both auxiliary
# bearings by a contact stiffness of the order of 10⁸ N/m, the rotor's lowest critical speed
# comes down to 89 Hz, close to the 83.3 Hz the rotor runs at (docs/model.md §13.1).

running_hz = cfg0.initial_state.spin_speed_rad_s / (2.0 * np.pi)
print(f"running speed {running_hz:.1f} Hz")
for label, springs in (("free journals", None), ("1e7 N/m at both ABs", [1e7, 1e7]),
                       ("1e8 N/m at both ABs", [1e8, 1e8])):
    speeds = fe.critical_speeds_hz(reduced, springs)
    print(f"  forward critical speeds, {label}: {', '.join(f'{f:.1f}' for f in speeds)} Hz")

# %%
# Mode shapes
# -----------
#
# The reduced matrices and the map T from the reduced coordinates to every node's x, y and
# tilts are attributes of the :class:`~rotordrop.fe.ReducedRotor`. An axisymmetric shaft's
# modes come in pairs of equal frequency, one in each plane; each pair is drawn once, as the
# lateral displacement of the nodes along the shaft. On the left, the fixed-interface modes the
# model keeps; on the right, the whole rotor's modes at standstill on 10⁸ N/m at both
# bearings, a stand-in for the journals pressed into them. There the rotor's bounce and rock
# on the contacts are no longer rigid: in the lowest mode the shaft's middle moves five times
# as far as its journals, and the second bends it into an S.


def planar_shape(coords):
    """A mode's lateral shape along the shaft (one value per node), its plane whichever it
    is: the leading singular vector of the nodes' (x, y)."""
    u = reduced.T @ coords
    xy = np.column_stack([u[0::4], u[1::4]])
    left, sing, _ = np.linalg.svd(xy, full_matrices=False)
    shape = left[:, 0] * sing[0]
    return shape / shape[np.argmax(np.abs(shape))]


n_b = 2 * len(station_nodes)  # the boundary coordinates: x, y of each journal point
stiff = reduced.K.copy()
stiff[np.arange(n_b), np.arange(n_b)] += 1e8
lam, vectors = eigh(stiff, reduced.M)
held_hz = np.sqrt(np.clip(lam, 0.0, None)) / (2.0 * np.pi)

fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11.0, 4.0), sharey=True, layout="constrained")
for j in range(3):
    basis = np.zeros(reduced.n)
    basis[n_b + 2 * j] = 1.0
    ax1.plot(z, planar_shape(basis), "o-", ms=3, lw=1.0,
             label=f"{reduced.fixed_interface_hz[2 * j]:.1f} Hz")
    ax2.plot(z, planar_shape(vectors[:, 2 * j]), "o-", ms=3, lw=1.0,
             label=f"{held_hz[2 * j]:.1f} Hz")
for ax, title in ((ax1, "fixed-interface modes (journal points held)"),
                  (ax2, "modes on 1e8 N/m at both ABs, at standstill")):
    for k in station_nodes:
        ax.axvline(z[k], color="0.5", ls="--", lw=0.8)
    ax.axhline(0.0, color="0.7", lw=0.6)
    ax.set(xlabel="height above the centre of mass [m]", title=title)
    ax.legend(fontsize=8)
ax1.set_ylabel("lateral displacement (normalised)")

# %%
# The drop
# --------
#
# The run is cut to 0.6 s, just past the whirl verdict at 0.5 s; at 16 modes a flexible
# drop costs about six times the rigid rotor's per simulated second (README, *Speed*).
# ``analysis.shaft_nodes`` asks the summary for the largest displacement of chosen nodes, here
# the shaft's ends, a disk and its middle.

disk = int(np.argmin(np.abs(z - 0.413)))
middle = int(np.argmin(np.abs(z)))
cfg = cfg0.with_overrides({"stop.t_end_s": 0.6,
                           "analysis.shaft_nodes": [0, disk, middle, rotor.n_nodes - 1]})
res = rd.simulate(cfg)
s = res.summary
print(f"termination {res.termination} at {s['t_end_s']:.3g} s, valid_result {s['valid_result']}")
for name in ("upper", "lower"):
    windows = ", ".join(f"{f / 1e3:.3g}" for f in s[f"{name}_max_normal_force_by_window_N"][:2])
    print(f"  {name} AB: whirl {s[f'{name}_whirl_direction']}, {s[f'{name}_n_radial_contacts']} "
          f"contacts, max normal force by window {windows} kN")

# %%
# The shaft's deflection
# ----------------------
#
# The summary reads every node's displacement u = T q from the run's reduced coordinates:
# the largest ‖u‖ of any node and where (``max_shaft_deflection_m``), the largest bending,
# ‖u‖ less the straight line through the two journal points (``max_shaft_bending_m``: the
# shaft's own deflection, 0 for a rigid motion), and the largest ‖u‖ of each node asked for.

print(f"largest displacement {s['max_shaft_deflection_m'] * 1e3:.3f} mm at node "
      f"{s['max_shaft_deflection_node']} ({z[s['max_shaft_deflection_node']]:+.3f} m)")
print(f"largest bending {s['max_shaft_bending_m'] * 1e3:.3f} mm at node "
      f"{s['max_shaft_bending_node']} ({z[s['max_shaft_bending_node']]:+.3f} m)")
for k in cfg.analysis.shaft_nodes:
    print(f"  node {k:2d} ({z[k]:+.3f} m): largest |u| {s[f'max_shaft_deflection_node_{k}_m'] * 1e3:.3f} mm")

# %%
# The shaft bends by about a third of a millimetre between its bearings, where the
# clearance is 0.19 mm: a rigid model has no such motion. The difference shows in the
# contacts. Over the first 100 ms the rigid counterpart, ``sun2021_b``, hits its upper bearing
# with up to 43.3 kN against the flexible rotor's 9.6 kN (its lower one with 60.8 kN against
# 3.7 kN), and over 20 s it whirls backward where the flexible rotor whirls forward
# (docs/model.md §13.1).
#
# :func:`~rotordrop.analysis.plots.plot_shaft` draws the deflected shape at the sample where a
# journal point is farthest out, with the envelope over the run;
# :func:`~rotordrop.analysis.shaft.node_displacements` returns the chosen nodes' x and y over
# time as a dataset.

plots.plot_shaft(res)

nodes = node_displacements(res, [disk, middle])
fig, ax = plt.subplots(figsize=(7.5, 3.6), layout="constrained")
for k in nodes["node"].values:
    r = np.hypot(nodes["x"].sel(node=k), nodes["y"].sel(node=k)) * 1e3
    ax.plot(nodes["time"], r, lw=0.8, label=f"node {k}, {float(nodes['height'].sel(node=k)):+.3f} m")
ax.set(xlabel="time [s]", ylabel="|u| [mm]",
       title="lateral displacement of a disk and of the shaft's middle")
ax.legend(fontsize=8)

# %%
# The contact forces
# ------------------
#
# :func:`~rotordrop.analysis.plots.plot_normal_force` draws both bearings' normal force
# against their ratings.

plots.plot_normal_force(res)
res.close()
