#!/bin/bash
# Driver of docs/jump_cause.md: the calibrated scene's sweep-up jump, FE (x_grading_probe --jumps up,
# each scene calibrated on its own mesh) and reduced (usm-reduced --study resonance), one change at
# a time. Usage: run.sh BUILD_DIR OUT_FILE CASE [key=value ...]; appends one JSON line per model.
set -euo pipefail
build=$1 out=$2 case=$3
shift 3
scene=comparisons/scenes/calibrated.json
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sets=()
for kv in "$@"; do sets+=(--set "$kv"); done
"$build/bin/usm-reduced" "$scene" --study resonance --quiet --out "$tmp/r" "${sets[@]}" >/dev/null
python3 - "$tmp/r/summary.json" "$case" "$@" >> "$out" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
r = s["resonance"]
print(json.dumps({"case": sys.argv[2], "model": "reduced", "overrides": sys.argv[3:],
                  "sweep_up_jump_hz": r.get("sweep_up_jump_hz")}))
PY
OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 "$build/bin/x_grading_probe" "$scene" --jumps up "$@" > "$tmp/fe.json"
python3 - "$case" "$tmp/fe.json" "$@" >> "$out" <<'PY'
import json, sys
d = json.load(open(sys.argv[2])); d.update({"case": sys.argv[1], "model": "fem", "overrides": sys.argv[3:]})
print(json.dumps(d))
PY
