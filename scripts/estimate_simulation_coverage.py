"""The simulation route's intervals over many records (docs/estimate.md, "The simulation
route"): 20 synthetic records of sun2021 drops with c_Tf drawn log-uniform in 0.05–3, their
touchdown perturbed (an offset of up to 20 µm, the unbalance's phase), 0.6 s at 10 kHz with
2 µm of noise; how many intervals cover their truth, and whether the backward records'
intervals lie above the machine's backward threshold.

    .venv/bin/python scripts/estimate_simulation_coverage.py        # ~5 min on one core
"""

from __future__ import annotations

import sys

import numpy as np

N_RECORDS = 20
CTF = "machine.stations.upper.bearing.friction_torque_coefficient"


def main() -> int:
    import rotordrop as rd
    from rotordrop.estimate import backward_onset, estimate
    from rotordrop.estimate_sbi import record_statistics
    from rotordrop.record import synth_record

    cfg = rd.load_preset("sun2021")
    onset = backward_onset(cfg)
    threshold = onset.threshold
    rng = np.random.default_rng(2026)
    covered, above, n_back, widths = 0, 0, 0, []
    print(f"backward onset of the case: c_Tf = {threshold:.4g} ({onset.backward_share:.0%} of "
          f"{onset.drops} touchdowns backward there, none at {onset.last_all_forward:.4g})")
    print("truth    regime    interval            covers  above threshold")
    for i in range(N_RECORDS):
        ctf = float(np.exp(rng.uniform(np.log(0.05), np.log(3.0))))
        over = {CTF: ctf, "stop.t_end_s": 0.6, "stop.stop_on_backward_whirl": False,
                "initial_state.x_m": float(rng.uniform(-2e-5, 2e-5)),
                "machine.rotor.unbalance_phase_rad": float(rng.uniform(0.0, 2 * np.pi))}
        rec = synth_record(rd.simulate(cfg.with_overrides(over)), 10_000.0, 2e-6, seed=i,
                           quantum_m=1e-7, spin_noise_rad_s=0.02)
        back = record_statistics(rec, cfg)[0] > 0.5
        try:
            out = estimate(rec, cfg, route="simulation")
            e = out["friction_torque_coefficient"]
            assert out["health_margin"]["backward_threshold"] == threshold
        except ValueError as exc:
            print(f"{ctf:<8.4g} refused: {exc}")
            continue
        ok = e["low"] <= ctf <= e["high"]
        covered += ok
        widths.append(e["high"] / e["low"])
        if back:
            n_back += 1
            above += e["low"] >= threshold
        print(f"{ctf:<8.4g} {'backward' if back else 'forward ':9} {e['low']:.4g} … "
              f"{e['high']:.4g}{'+' if e['open_above'] else ' '}   {'yes' if ok else 'NO ':6}  "
              f"{('yes' if e['low'] >= threshold else 'NO') if back else '-'}"
              f"{'' if e['matched'] else '   (no drop matched: its regime span)'}")
    print(f"\ncovered {covered} of {N_RECORDS}; backward records {n_back}, their intervals "
          f"above the threshold {above} of {n_back}; median high/low {np.median(widths):.3g}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
