#!/usr/bin/env python3
"""Tables of docs/x_grading.md from the probe's JSON lines: per family (degree, fraction, top ratio)
and quantity, the values on the three meshes N1 < N2 = 2 N1 < N3 = 2 N2 (every direction doubled),
the observed order p = log2(|v1 - v2| / |v2 - v3|), and Richardson's error estimates
  middle mesh: |v2 - v3| 2^p / (2^p - 1),   finest mesh: |v2 - v3| / (2^p - 1),
relative to |v3|; no estimate (n/a) where the differences do not shrink (p <= 0).
Usage: richardson.py RUNS.jsonl [N1 N2 N3]"""
import json, math, sys
from collections import defaultdict

runs = [json.loads(l) for l in open(sys.argv[1]) if l.strip().startswith("{")]
levels = list(map(int, sys.argv[2:5])) if len(sys.argv) > 4 else [32, 64, 128]
fam = defaultdict(dict)
for r in runs:
    fam[(r["degree"], r["fraction"], r["top_ratio"])][r["cells"]] = r
Q = ["alpha", "b_m", "c_m", "moment_amplitude_n", "motor_force_n", "no_load_speed_m_s"]
for key in sorted(fam):
    f = fam[key]
    if not all(n in f for n in levels):
        continue
    print(f"\n### p = {key[0]}, contact_half_cell_fraction = {key[1]}, stator_top_cell_ratio = {key[2]}\n")
    print("| mesh | t normal [s] | t operating point [s] | " + " | ".join(Q) + " |")
    print("|" + "---|" * (3 + len(Q)))
    for n in levels:
        r = f[n]
        vals = [f"{r[q]:.7g}" if q in r else "-" for q in Q]
        print(f"| {n}x{n // 4} | {r.get('t_normal_s', float('nan')):.2f} | {r.get('t_operating_point_s', float('nan')):.2f} | " + " | ".join(vals) + " |")
    orders, em, ef = [], [], []
    for q in Q:
        v = [f[n].get(q) for n in levels]
        if any(x is None for x in v):
            orders.append("-"), em.append("-"), ef.append("-")
            continue
        d1, d2 = abs(v[0] - v[1]), abs(v[1] - v[2])
        if d2 == 0 or d1 <= d2:
            orders.append("n/a" if d2 else "exact"), em.append(f"n/a (|v2-v3| = {d2 / abs(v[2]):.1e})"), ef.append("n/a")
            continue
        p = math.log(d1 / d2, 2)
        orders.append(f"{p:.2f}")
        em.append(f"{d2 * 2**p / (2**p - 1) / abs(v[2]):.1e}")
        ef.append(f"{d2 / (2**p - 1) / abs(v[2]):.1e}")
    print("| observed order | | | " + " | ".join(orders) + " |")
    print(f"| rel. error {levels[1]}x{levels[1] // 4} | | | " + " | ".join(em) + " |")
    print(f"| rel. error {levels[2]}x{levels[2] // 4} | | | " + " | ".join(ef) + " |")
