#!/usr/bin/env python3
"""The table of docs/jump_cause.md §2d: the share of the FE - Bernoulli-Euler difference that each
reduced row of runs_timoshenko.jsonl reproduces, against the FE rows of runs.jsonl (p2 64 x 16).
  timoshenko_shares.py [runs_timoshenko.jsonl] [runs.jsonl]"""
import json
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
rows = [json.loads(l) for l in open(sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "runs_timoshenko.jsonl"))]
cases = {"base": (1.0, 0.34), "slender_0.5": (0.5, 0.34), "slender_0.25": (0.25, 0.34), "slender_0.125": (0.125, 0.34),
         "nu0_slender_1": (1.0, 0.0), "nu0_slender_0.5": (0.5, 0.0), "nu0_slender_0.25": (0.25, 0.0)}
fem = {}
for line in open(sys.argv[2] if len(sys.argv) > 2 else os.path.join(here, "runs.jsonl")):
    r = json.loads(line)
    if r["model"] == "fem" and r["case"] in cases:
        fem[cases[r["case"]]] = r
# §3: runs.jsonl holds the s = 1/8 sweep's spurious pre-fix jump (38079.47 Hz); the fixed sweep
# on the same mesh ends at 42491.017 Hz
for key, jump in {(0.125, 0.34): 42491.017}.items():
    if key in fem and fem[key].get("sweep_up_jump_hz", 0) < 40000:
        fem[key] = dict(fem[key], sweep_up_jump_hz=jump)
quantities = ("alpha", "b_m", "c_m", "moment_amplitude_n", "sweep_up_jump_hz")
print("| s | nu | theory | surface offset | " + " | ".join(quantities) + " |")
print("| --- | --- | --- | --- |" + " --- |" * len(quantities))
for r in rows:
    key = (r["s"], r["nu"])
    base = next(x for x in rows if x["s"] == r["s"] and x["nu"] == r["nu"] and x["theory"] == "bernoulli_euler"
                and x.get("surface_offset", "none") == "none")
    if r is base or key not in fem:
        continue
    cells = []
    for q in quantities:
        if r.get(q) is None or base.get(q) is None or fem[key].get(q) is None:
            cells.append("—" + (f" ({r.get('sweep_up_end')})" if q == "sweep_up_jump_hz" else ""))
            continue
        change, target = r[q] - base[q], fem[key][q] - base[q]
        cells.append(f"{change:+.3g} ({100 * change / target:.0f} %)")
    print(f"| {r['s']:g} | {r['nu']:g} | {r['theory']} | {r.get('surface_offset', 'none')} | " + " | ".join(cells) + " |")
