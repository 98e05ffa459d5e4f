#!/bin/bash
# docs/x_damping.md section 6.5: the entry exponent with the stator's density changed, one change at a
# time (p3 64x16, r = 0.1, power 3; a first run with the focus at 1.9297 mm, then the focus on that
# run's entry). Writes r<RHO>_d<F>_b/normal_force.csv in the current folder (fit: entry_exponent_fit.py).
# The rows at the scene's density (d<F>_b) are section 6.2's runs: the same commands without the
# density override.
B=${B:-build/bin}; S=${S:-comparisons/scenes/reference.json}
for F in 2 4; do for R in 88 4400 9240; do
  common="--set models.fem.degree=3 --set models.fem.cells_per_wavelength=64 --set models.fem.stator_cells_through_height=16 --set models.fem.stator_top_cell_ratio=0.1 --set models.fem.x_focus_power=3 --set motor.layer.normal_damping_factor=$F --set motor.stator.density_kg_m3=$R"
  $B/usm-fem $S --study normal_contact --quiet --out r${R}_d${F}_a $common --set "models.fem.x_focus_m=[1.9297e-3]" >/dev/null 2>&1
  c=$(python3 -c "import json;print(repr(json.load(open('r${R}_d${F}_a/summary.json'))['normal_contact']['c_m']))")
  $B/usm-fem $S --study normal_contact --quiet --out r${R}_d${F}_b $common --set "models.fem.x_focus_m=[$c]" >/dev/null 2>&1
  echo "F=$F rho=$R rc=$? c_first=$c c=$(python3 -c "import json;print(repr(json.load(open('r${R}_d${F}_b/summary.json'))['normal_contact']['c_m']))")"
done; done
