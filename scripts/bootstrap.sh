#!/usr/bin/env bash
# One-step set-up on a fresh Debian 12 machine (as root): packages, configure, build; then
#   bootstrap.sh report   runs the reference validation (usm-compare) and writes out/report/
#   bootstrap.sh test     runs the test suite (ctest: unit, fem and regression labels)
#   bootstrap.sh build    only sets up and builds
# USM_BUILD_DIR (default build) and USM_REPORT_DIR (default out/report) move the two folders; the
# test suite runs "bootstrap.sh report" itself with its own build folder (test readme_main_command).
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-report}
packages=(cmake g++ make libdeal.ii-dev libeigen3-dev gmsh libboost-test-dev libboost-math-dev
          nlohmann-json3-dev libcli11-dev libfmt-dev gnuplot-nox ccache python3)
missing=()
for p in "${packages[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[bootstrap] installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
# OpenMPI refuses to run as root without these (tests and CI run as root)
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
build=${USM_BUILD_DIR:-build}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j2
case "$mode" in
  build) ;;
  report)
    "$build"/bin/usm-compare comparisons/scenes/reference.json --out "${USM_REPORT_DIR:-out/report}" ;;
  test)
    cd "$build" && ctest --output-on-failure -j2 --timeout 1200 ;;
  *) echo "usage: $0 [report|test|build]" >&2; exit 2 ;;
esac
