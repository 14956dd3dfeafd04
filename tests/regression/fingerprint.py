"""The numbers of six runs as one JSON file, to hold a refactor to bit-identical results.

    .venv/bin/python -m tests.regression.fingerprint write OUT.json     # this checkout
    PYTHONPATH=OTHER/src .venv/bin/python -m tests.regression.fingerprint write BASE.json
    .venv/bin/python -m tests.regression.fingerprint compare BASE.json OUT.json

``compare`` lists every summary value, statistic and signal sum of the first file that differs
in the second, or is missing there (NaN equals NaN; wall times are left out), and exits 1 if any
does; keys only the second file has are counted. The pinned tests hold two short runs to a
tolerance; this holds six longer ones, both models, exactly.
"""

from __future__ import annotations

import json
import math
import sys

CASES = [
    ("sun2021", {"stop.t_end_s": 0.3}),
    ("sun2021", {"stop.t_end_s": 0.3, "auxiliary_bearing.friction_torque_coefficient": 2.0}),
    ("sun2021", {"stop.t_end_s": 0.6, "auxiliary_bearing.friction_torque_coefficient": 0.5}),
    ("sun2021_calibrated", {"stop.t_end_s": 0.3}),
    ("sun2021_b", {"stop.t_end_s": 0.3}),
    ("sun2021_b", {"stop.t_end_s": 0.3, "auxiliary_bearing.friction_torque_coefficient": 1.5}),
]


def write(path: str) -> None:
    import numpy as np

    import rotordrop as rd

    out = []
    for name, ov in CASES:
        res = rd.simulate(rd.load_preset(name).with_overrides(ov))
        summary = {k: v for k, v in res.summary.items()
                   if isinstance(v, (int, float, str, bool)) or v is None}
        stats = {k: v for k, v in res.stats.items() if "wall" not in k}
        ds = res.dataset
        # The first station's (a run file of a rotordrop before stations has only that one).
        sig = {v: float(np.nansum(np.abs(
                   (ds[v].isel(station=0) if "station" in ds[v].dims else ds[v]).values)))
               for v in ("x", "normal_force", "normal_force_peak") if v in ds}
        out.append({"case": name, "ov": ov, "summary": summary, "stats": stats, "sig": sig,
                    "n_contact_log": int(ds.sizes.get("contact", 0))})
    with open(path, "w") as f:
        json.dump(out, f, indent=1, sort_keys=True, default=str)


def compare(a_path: str, b_path: str) -> int:
    with open(a_path) as f:
        a = json.load(f)
    with open(b_path) as f:
        b = json.load(f)
    n = bad = added = 0
    for x, y in zip(a, b, strict=True):
        for sec in ("summary", "stats", "sig"):
            for k in sorted(set(x[sec]) | set(y[sec])):
                if "wall" in k:
                    continue
                if k not in x[sec]:  # a new key: nothing to hold it to
                    added += 1
                    continue
                va, vb = x[sec].get(k), y[sec].get(k)
                n += 1
                same = va == vb or (isinstance(va, float) and isinstance(vb, float)
                                    and math.isnan(va) and math.isnan(vb))
                if not same:
                    bad += 1
                    print(f"{x['case']} {x['ov']} {sec}.{k}: {va!r} -> {vb!r}")
        if x["n_contact_log"] != y["n_contact_log"]:
            bad += 1
            print(f"{x['case']} {x['ov']} contact log rows: {x['n_contact_log']} -> {y['n_contact_log']}")
    print(f"{n} values compared, {bad} differ ({added} keys new in the second file)")
    return 1 if bad else 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "write":
        write(sys.argv[2])
    elif len(sys.argv) == 4 and sys.argv[1] == "compare":
        sys.exit(compare(sys.argv[2], sys.argv[3]))
    else:
        sys.exit(__doc__)
