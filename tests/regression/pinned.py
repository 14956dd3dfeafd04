"""Pinned regression cases. Regenerate after a reviewed change with:

    .venv/bin/python -m tests.regression.pinned

and review the diff of tests/regression/data/*.json before committing it. The
``*_pre_spin_frame.json`` files are not regenerated: they hold what the integrator gave before
the spin frame, which its inertial frame must still give (to the pinned tolerances).
"""

import json
from pathlib import Path

import rotordrop as rd
from rotordrop.config import PRE_SPIN_FRAME_SOLVER

DATA = Path(__file__).parent / "data"
CASES = {
    "sun2021_50ms": {"stop.t_end_s": 0.05},
    "sun2021_ctf2_50ms": {"stop.t_end_s": 0.05, "auxiliary_bearing.friction_torque_coefficient": 2.0},
}
FLOAT_KEYS = ("max_normal_force_N", "max_radial_deflection_m", "first_radial_contact_s",
              "first_axial_contact_s", "final_spin_speed_rad_s", "final_inner_ring_speed_rad_s",
              "final_axial_position_m")
INT_KEYS = ("n_radial_contacts", "n_axial_contacts")
COST_KEYS = ("n_steps_accepted", "n_steps_rejected", "n_events")


PRE_SPIN_FRAME = {f"solver.{k}": v for k, v in PRE_SPIN_FRAME_SOLVER.items()}


def run(name: str, policy: dict | None = None) -> dict:
    res = rd.simulate(rd.load_preset("sun2021").with_overrides({**CASES[name], **(policy or {})}))
    s = res.summary
    return {"termination": s["termination"], **{k: s[k] for k in FLOAT_KEYS + INT_KEYS + COST_KEYS}}


if __name__ == "__main__":
    DATA.mkdir(exist_ok=True)
    for name in CASES:
        (DATA / f"{name}.json").write_text(json.dumps(run(name), indent=1, sort_keys=True) + "\n")
        print("wrote", name)
