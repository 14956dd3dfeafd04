"""How far sun2021's backward onset over 8 touchdowns (the health margin's threshold,
``estimate.backward_onset``) moves with the integrator's numerics (docs/estimate.md): the onset,
and every grid point's 8 touchdowns from c_Tf = 0.1 to 0.7 (``b`` backward, ``.`` forward), for
today's defaults, rtol ÷ 10, the step caps ÷ 10, and the step policy of before the spin frame
with rtol 1e-6 and ÷ 10. About a minute on one core.

    .venv/bin/python scripts/onset_spread.py
"""

from __future__ import annotations

import math


def main() -> None:
    import rotordrop as rd
    from rotordrop.config import PRE_SPIN_FRAME_SOLVER
    from rotordrop.estimate import THRESHOLD_BASE, THRESHOLD_STEP, backward_onset
    from rotordrop.estimate_sbi import perturbed_touchdowns

    ctf = "machine.stations.upper.bearing.friction_torque_coefficient"
    pre = {f"solver.{k}": v for k, v in PRE_SPIN_FRAME_SOLVER.items()}
    m = rd.load_preset("sun2021")
    policies = {
        "defaults": {}, "rtol / 10": {"solver.rtol": 1e-7},
        "caps / 10": {"solver.max_step_contact_s": 1e-4, "solver.contact_period_fraction": 0.05},
        "before the spin frame": pre, "before, rtol / 10": {**pre, "solver.rtol": 1e-7},
    }
    k_from = math.ceil(math.log(0.1 / THRESHOLD_BASE) / math.log(THRESHOLD_STEP))
    k_to = math.ceil(math.log(0.7 / THRESHOLD_BASE) / math.log(THRESHOLD_STEP))
    for name, over in policies.items():
        machine = m.with_overrides(over)
        onset = backward_onset(machine)
        base = machine.with_overrides({"stop.t_end_s": machine.stop.whirl_check_time_s,
                                       "stop.stop_on_backward_whirl": False})
        starts = [{}, *perturbed_touchdowns(machine, 7)]
        cells, n_back = [], 0
        for k in range(k_from, k_to):
            c = THRESHOLD_BASE * THRESHOLD_STEP ** k
            dirs = "".join("b" if rd.simulate(base.with_overrides({**o, ctf: c})).summary[
                "whirl_direction"] == "backward" else "." for o in starts)
            n_back += dirs.count("b") if c > 0.37 else 0
            cells.append(f"{c:.3f}:{dirs}")
        print(f"{name}: onset {onset.threshold:.3f} ({onset.backward_share:.3f} backward there); "
              f"{n_back} backward touchdowns above 0.37")
        print("   " + " ".join(cells), flush=True)


if __name__ == "__main__":
    main()
