#!/usr/bin/env python3
"""Runs x_grading_probe on the reference scene for one family (degree, grading; meshes N x N/4 doubled)
and appends one JSON line per mesh to the given file. Usage:
  run_family.py OUT.jsonl DEGREE FRACTION TOP_RATIO N1 [N2 ...] [--no-load] [--probe V]"""
import json, os, subprocess, sys

args = sys.argv[1:]
no_load = "--no-load" in args
if no_load:
    args.remove("--no-load")
probe = "-0.3011066301769623"  # half the FE no-load speed on the scene's mesh (the FE convergence study's probe)
if "--probe" in args:
    i = args.index("--probe"); probe = args[i + 1]; del args[i:i + 2]
out, p, f, r = args[0], args[1], args[2], args[3]
exe = os.environ.get("PROBE", "/work/grade/build/tests/fem_planar/x_grading_probe")
scene = "/work/grade/comparisons/scenes/reference.json"
for n in map(int, args[4:]):
    cmd = [exe, scene, "--probe", probe] + (["--no-load"] if no_load else []) + [
        f"models.fem.degree={p}", f"models.fem.cells_per_wavelength={n}",
        f"models.fem.stator_cells_through_height={n // 4}",
        f"models.fem.contact_half_cell_fraction={f}", f"models.fem.stator_top_cell_ratio={r}"]
    res = subprocess.run(cmd, capture_output=True, text=True,
                         env=dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1"))
    line = res.stdout.strip().splitlines()[-1] if res.stdout.strip() else json.dumps(
        {"degree": int(p), "cells": n, "fraction": float(f), "top_ratio": float(r), "error": res.stderr[-500:]})
    with open(out, "a") as fo:
        fo.write(line + "\n")
    print(" ".join(cmd[1:]), "->", line, flush=True)
