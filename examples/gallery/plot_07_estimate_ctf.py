"""
How worn is the bearing? c_Tf from a recorded touchdown
=======================================================

The ring friction torque coefficient c_Tf decides whether a drop whirls forward or backward,
and it grows as an auxiliary bearing wears, dries out or gets dirty; it cannot be measured in
the machine, but a touchdown record tells it. This example reads a record of one drop (the
journal's x and y at the bearing and the spin speed), estimates c_Tf from the spin-down with
its interval, and finds how far the machine is from the c_Tf at which it would start to whirl
backward. It is for operators of AMB machines who keep their drop records and want a health
number from each (docs/estimate.md).
"""

# %%
# The record and its machine
# --------------------------
#
# ``examples/record_sun2021_ctf0.2.parquet`` is a synthetic record: a 1.5 s drop of the
# paper's machine at c_Tf = 0.2, sampled at 5 kHz with 2 µm of sensor noise, 0.1 µm
# quantisation and a noisy tachometer, as ``rotordrop synth-record`` makes them. Its machine
# is ``examples/record_machine.toml`` (preset ``sun2021``): the estimate reads its rotor and
# bearing, not its c_Tf. The case file's ``[record]`` section names the record's columns and
# units, and :func:`rotordrop.record.read_record` converts them to SI as it reads.

from pathlib import Path

import matplotlib
import matplotlib.pyplot as plt
import numpy as np

import rotordrop as rd
from rotordrop.estimate import estimate, whirl_speed
from rotordrop.record import read_record, read_record_spec

matplotlib.use("Agg")  # no window when run as a script (sphinx-gallery does the same)

# sphinx-gallery runs an example in its own folder, examples/gallery/; the record and its case
# lie in the folder above (the second entry lets the script run from the repository's root).
EXAMPLES = next(p for p in (Path(".."), Path("examples")) if (p / "record_machine.toml").is_file())
CASE = EXAMPLES / "record_machine.toml"

cfg = rd.load_config(CASE)
spec = read_record_spec(CASE)  # the case file's [record] section: the record's column names
record = read_record(EXAMPLES / "record_sun2021_ctf0.2.parquet", spec)
print(f"machine: {cfg.case_name}")
print(f"record: {record.time_s.size} samples at {record.rate_hz:g} Hz over "
      f"{record.time_s[-1] - record.time_s[0]:.3g} s, stations {', '.join(record.planes)}, "
      f"sensor noise {record.noise_m * 1e6:g} µm")

# %%
# The estimate
# ------------
#
# Once the rotor rolls round its bearing in co-rotating forward whirl, the journal and the
# inner ring turn together and the ring torque alone slows them: (J_p + J_IR) dΩ/dt ≈ −c_Tf T,
# T Palmgren's torque at the measured speed and loads (docs/model.md §11, case V14). The direct route
# of :func:`rotordrop.estimate.estimate` finds the longest stretch of steady forward whirl,
# fits a straight line to the spin over it, and divides. Its small bias is measured on a
# simulation of the machine's own case at the first estimate and taken out, and its whole
# size is kept in the interval, which makes the interval a conservative bound.
#
# With ``margin=True`` (the default) it also searches the c_Tf at which the machine starts to
# whirl backward: the first point of a grid at which any of eight touchdowns (the case's own
# start and seven perturbed ones) does. That search and the bias check run some hundred short
# drops, a few seconds here. Nothing is shortened in this example.

out = estimate(record, cfg)
e = out["friction_torque_coefficient"]
print(f"c_Tf = {e['estimate']:.4g} (95 %: {e['low']:.4g} … {e['high']:.4g}), {e['method']}")
print(f"  steady window {e['window_s'][0]:.3g}–{e['window_s'][1]:.3g} s, deceleration "
      f"{e['deceleration_rad_s2']:.4g} ± {e['deceleration_stderr_rad_s2']:.2g} rad/s² at "
      f"{e['mean_spin_speed_rad_s']:.1f} rad/s")
print(f"  Palmgren torque {e['palmgren_torque_N_m']:.4g} N m, inertia {e['inertia_kg_m2']:.4g} kg m², "
      f"raw estimate {e['raw_estimate']:.4g}, bias removed {e['bias_removed']:+.2g}")
print(f"  the record was made at c_Tf = 0.2: error {(e['estimate'] / 0.2 - 1.0) * 100:+.3f} %")

m = out["health_margin"]
print(f"backward whirl from c_Tf = {m['backward_threshold']:.4g} "
      f"({m['backward_share_at_threshold']:.0%} of {m['threshold_drops']} touchdowns there; none "
      f"at {m['last_all_forward']:.4g})")
print(f"margin {m['margin']:.4g} ({m['threshold_over_estimate']:.3g} × the estimate), "
      f"{m['margin_low']:.4g} from the interval's upper end")

# %%
# The estimate is within 0.02 % of the c_Tf the record was made with, and its interval is
# ±0.5 %. The machine starts to whirl backward at about 2.5 times that c_Tf: a bearing whose
# torque grows by that factor would put the machine into the band of mixed outcomes, where a
# drop whirls forward or backward depending on its touchdown. The onset is resolved by eight
# drops per point, so it is the margin's conservative end, not a hard floor: single drops
# below it may whirl backward, and the onset itself moves with the integrator's numerics as
# much as chaotic drops do (docs/estimate.md).

# %%
# The spin-down and its fit
# -------------------------
#
# The tachometer's record with the fitted line over the steady window, and the test that
# chose the window: the journal's whirl speed (:func:`rotordrop.estimate.whirl_speed`, the
# orbit angle's slope over 20 ms) against the spin, within 5 % of it in co-rotating forward
# whirl. The first 0.2 s of the stretch are left out, the end of the transition.

t0, t1 = e["window_s"]
t_mid = 0.5 * (t0 + t1)
fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(8.0, 6.0), sharex=True, layout="constrained")
ax1.plot(record.time_s, record.spin_speed_rad_s, lw=0.5, color="C0", label="tachometer")
t_fit = np.array([t0, t1])
ax1.plot(t_fit, e["mean_spin_speed_rad_s"] - e["deceleration_rad_s2"] * (t_fit - t_mid),
         color="C3", lw=1.5, label=f"fit: −{e['deceleration_rad_s2']:.4g} rad/s²")
ax1.axvspan(t0, t1, color="C3", alpha=0.08, lw=0, label="steady window")
ax1.set(ylabel="spin speed [rad/s]", title=f"spin-down: c_Tf = {e['estimate']:.4g}")
ax1.legend(fontsize=8)

ratio = whirl_speed(record, "upper") / record.spin_speed_rad_s
ax2.plot(record.time_s, ratio, lw=0.6, color="C0", label="whirl speed / spin speed")
ax2.axhspan(0.95, 1.05, color="C2", alpha=0.15, lw=0, label="co-rotating (±5 %)")
ax2.axvspan(t0, t1, color="C3", alpha=0.08, lw=0)
ax2.set(xlabel="time [s]", ylabel="whirl / spin", ylim=(-0.5, 2.0))
ax2.legend(fontsize=8, loc="lower right")

# %%
# The margin to backward whirl
# ----------------------------
#
# The estimate with its interval on the c_Tf axis, beside the onset of backward whirl and the
# last grid point at which all eight touchdowns whirled forward.

fig, ax = plt.subplots(figsize=(8.0, 2.6), layout="constrained")
ax.errorbar([e["estimate"]], [0.0], xerr=[[e["estimate"] - e["low"]], [e["high"] - e["estimate"]]],
            fmt="o", color="C0", capsize=4, label="estimate (95 %)")
ax.axvline(m["last_all_forward"], color="C2", ls=":", label="last c_Tf with every drop forward")
ax.axvline(m["backward_threshold"], color="C3", ls="--", label="onset of backward whirl")
ax.annotate("", xy=(m["backward_threshold"], 0.5), xytext=(e["estimate"], 0.5),
            arrowprops={"arrowstyle": "<->", "color": "0.3"})
ax.text(0.5 * (e["estimate"] + m["backward_threshold"]), 0.6, f"margin {m['margin']:.3g}",
        ha="center", fontsize=9)
# wide enough for the estimate's interval and the onset, whatever the record
onset = m["backward_threshold"] if np.isfinite(m["backward_threshold"]) else 0.0
x_max = 1.15 * max(e["high"], onset)
ax.set(xlim=(0.0, x_max), ylim=(-1.0, 1.0), yticks=[], xlabel="friction torque coefficient c_Tf",
       title="health margin")
ax.legend(fontsize=8, loc="lower right")
