"""
Does the auxiliary bearing survive this drop?
=============================================

The question an AMB designer asks of a touchdown bearing: after this drop, is the bearing still
fit for service, and how many drops like it can it take? rotordrop answers it in one run when
the case sets the machine's limits and gives the station a thermal network: the contact stress
at the races, the temperatures of the bearing's parts and what their growth does to the
clearance and the preload, the damage one drop does, and a verdict, PASS or FAIL, with the
criterion that decided it. The case is ``examples/thermal_drop.toml``, the paper's drop with
the heat added (docs/survival.md explains every number).
"""

# %%
# The case and its limits
# -----------------------
#
# ``thermal_drop.toml`` is preset ``sun2021`` at its c_Tf of 0.1 with a thermal network at the
# station (sleeve, inner ring, balls, outer ring and housing, heated by the rub and by the
# bearing's friction; docs/model.md §12) whose growth is fed back into the contact, and an
# ``[analysis.limits]`` table. Each limit set is one criterion of the verdict, judged at the
# worst station.

from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt

import rotordrop as rd
from rotordrop.analysis import plots
from rotordrop.analysis.summary import validity_warnings
from rotordrop.analysis.verdict import verdict_lines

matplotlib.use("Agg")  # no window when run as a script (sphinx-gallery does the same)

# sphinx-gallery runs an example in its own folder, examples/gallery/; the case files lie in
# the folder above (the second entry lets the script run from the repository's root too).
EXAMPLES = next(p for p in (Path(".."), Path("examples")) if (p / "thermal_drop.toml").is_file())

cfg = rd.load_config(EXAMPLES / "thermal_drop.toml")
limits = cfg.analysis.limits
print(f"case: {cfg.case_name}, {cfg.stop.t_end_s:g} s")
print(f"limits: contact pressure {limits.max_contact_pressure_Pa / 1e9:g} GPa, temperature "
      f"{limits.max_temperature_K - 273.15:g} °C, at least {limits.min_drops:g} drops")

# %%
# The drop
# --------
#
# The full 20 s of the paper's forward drop: it takes about a second to compute, and the
# temperatures are still rising at its end, so a shorter run would understate them.

res = rd.simulate(cfg)
s = res.summary
print(f"termination {res.termination}, whirl {s['whirl_direction']}, valid_result "
      f"{s['valid_result']}")

# %%
# The numbers behind the verdict
# ------------------------------
#
# The summary has them under their own keys (docs/survival.md lists them all): the largest
# Hertz pressure at either race, the hottest temperature of each node, the heat, the thermal
# growth, and the damage of the drop by rainflow counting of the ball loads and
# Palmgren–Miner against the ISO 281 rating life, which gives the drops the bearing allows.

print(f"largest contact pressure {s['max_contact_pressure_Pa'] / 1e9:.3f} GPa "
      f"(validity {s['validity_contact_pressure_Pa'] / 1e9:.2g} GPa), "
      f"max normal force {s['max_normal_force_N'] / 1e3:.3g} kN")
ambient = cfg.machine.stations[0].thermal.ambient_temperature_K
for node in ("sleeve", "inner_ring", "balls", "outer_ring", "housing"):
    hottest = s[f"max_temperature_{node}_K"]
    print(f"  {node:10s} {hottest - 273.15:6.1f} °C (+{hottest - ambient:4.1f} K) at "
          f"{s[f'max_temperature_{node}_time_s']:.3g} s")
print(f"hottest node: {s['hottest_node']}; heat generated {s['heat_generated_J'] / 1e3:.2f} kJ, "
      f"{s['heat_to_ambient_J'] / 1e3:.2f} kJ of it to the surroundings")
opening = float(res.dataset["radial_clearance"].max()) - cfg.machine.stations[0].radial_clearance_m
print(f"thermal approach of the pair (its preload) up to {s['max_thermal_approach_m'] * 1e6:.1f} µm; "
      f"the clearance opens by up to {opening * 1e6:.1f} µm")
print(f"damage per drop {s['damage_per_drop']:.3g} ({s['n_load_cycles']:g} ball-load cycles): "
      f"{s['allowable_drops']:.3g} drops like this one allowed")
print(f"severity (journal speed against the bearing over Ω(0) c): max {s['severity_max']:.2f}, "
      f"RMS {s['severity_rms']:.2f}")

# %%
# The verdict
# -----------
#
# ``verdict`` is ``pass`` when every criterion holds, ``fail`` when one does not (its keys in
# ``verdict_failed``), ``invalid`` for a run that broke an invariant, and ``not_judged``
# without limits; per criterion the summary has the limit, the worst station's value and
# whether it passed. :func:`rotordrop.analysis.verdict.verdict_lines` writes it as the
# command line prints it.

print("\n".join(verdict_lines(s)))

# %%
# The drop passes: the races see 3.06 GPa against the 4.2 GPa limit, the balls reach about
# 90 °C against the grease's 120 °C, and the bearing allows some 22 000 drops like this one
# against the 10 required. The balls warm most, by about 70 K, while the outer ring stays
# within about 12 K, so the pair's thermal approach, its preload, grows to about 31 µm.
# The damage is a ranking basis rather than a certified life: ISO 281 is written for
# normal operation, not for impacts (docs/survival.md).

# %%
# Temperatures and thermal growth
# -------------------------------
#
# :func:`~rotordrop.analysis.plots.plot_temperatures` draws each node's temperature with the
# limit, and on its right axis the clearance's change and the pair's thermal approach.
# :func:`~rotordrop.analysis.plots.plot_contact_pressure` draws the largest Hertz pressure
# against the bearing model's validity pressure.

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.0, 7.0), layout="constrained")
plots.plot_temperatures(res, ax=ax1)
plots.plot_contact_pressure(res, ax=ax2, window=(0.0, 0.5))
res.close()

# %%
# When it fails
# -------------
#
# The same bearing, worn or dry, with a ring friction torque coefficient of 2: the drop runs
# into a backward dry whip and the paper's stop rule ends it at 0.5 s. It fails every
# criterion. A run stopped in backward whirl fails the drops criterion whatever its damage so
# far, since the whirl, and the damage it does, would have gone on. The whip's contact
# pressure passes the validity pressure at 0.2 s, where the bearing model's range ends (the
# last line says so, and the figures shade it), and as the whip locks in, at about 0.27 s,
# the heat of the rub takes the balls past the grease's limit within a few milliseconds.
# Both numbers lie past the model's range: they show where the drop is heading, not loads
# and temperatures the bearing would reach as computed.

worn = rd.simulate(cfg.with_overrides(
    {"machine.stations.upper.bearing.friction_torque_coefficient": 2.0}))
w = worn.summary
print(f"c_Tf = 2: termination {worn.termination}, whirl {w['whirl_direction']} ({w['whirl_kind']}), "
      f"hottest node {w['hottest_node']}")
print("\n".join(verdict_lines(w)))
for line in validity_warnings(w, worn.config):
    print(line)

fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.0, 7.0), layout="constrained")
plots.plot_temperatures(worn, ax=ax1)
plots.plot_contact_pressure(worn, ax=ax2)
worn.close()
