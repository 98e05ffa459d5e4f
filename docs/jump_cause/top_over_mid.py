#!/usr/bin/env python3
"""The FE stator's top-surface first harmonic over its mid-plane one (docs/jump_cause.md §2d): the
summary's normal_contact.stator_top_amplitude_m or, for runs older than stop 33, from the normal_force.csv (x_m, stator_top_w_m; samples per cell, shared cell ends repeated) and the
summary's stator_amplitude_m (the prescribed mid-plane first harmonic) of `usm-fem SCENE --study
normal_contact --out DIR` runs, with the first-order Poisson offset 1 - nu (k h_s)^2 / 8 beside it.
  top_over_mid.py DIR [DIR ...]"""
import csv
import json
import math
import os
import sys

for d in sys.argv[1:]:
    scene = json.load(open(os.path.join(d, "scene.json")))
    rows = list(csv.DictReader(open(os.path.join(d, "normal_force.csv"))))
    x = [float(r["x_m"]) for r in rows]
    w = [float(r["stator_top_w_m"]) for r in rows]
    lam = scene["motor"]["wavelength_m"]
    k = 2 * math.pi / lam

    def project(f):  # trapezoid rule per sample interval: exact for the repeated cell ends
        return 2 / lam * sum(0.5 * (f(x[i]) * w[i] + f(x[i + 1]) * w[i + 1]) * (x[i + 1] - x[i]) for i in range(len(x) - 1))

    nc = json.load(open(os.path.join(d, "summary.json")))["normal_contact"]
    # since stop 33 the FE summary has it (Gauss quadrature on the FE traces); older runs: the CSV
    top = nc.get("stator_top_amplitude_m") or math.hypot(project(lambda t: math.cos(k * t)), project(lambda t: math.sin(k * t)))
    st = scene["motor"]["stator"]
    first_order = 1 - st["poisson_ratio"] * (k * st["height_m"]) ** 2 / 8
    print(json.dumps({"dir": d, "height_m": st["height_m"], "poisson_ratio": st["poisson_ratio"],
                      "top_over_mid": top / nc["stator_amplitude_m"], "first_order_poisson_offset": first_order,
                      "alpha": nc["alpha"]}))
