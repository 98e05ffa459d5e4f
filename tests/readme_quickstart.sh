#!/usr/bin/env bash
# The README's quick start, tested as written: its code block must hold exactly two commands, the
# second must be the one .ci/run calls, and the first (the main job) is run word for word (no shell
# re-reads it) with this build folder and a report folder of the test's own:
#   readme_quickstart.sh SOURCE_DIR BUILD_DIR REPORT_DIR
set -euo pipefail
src=$1 build=$2 report=$3
cd "$src"
mapfile -t commands < <(awk '/^## Quick start/ {inside = 1; next}
                             inside && /^```/ {fence++; if (fence == 2) exit; next}
                             inside && fence == 1 {print}' README.md |
                        sed -e 's/[[:space:]]#.*$//' -e 's/[[:space:]]*$//' | grep -v '^$' || true)
if [ ${#commands[@]} -ne 2 ]; then
  echo "README.md quick start: expected exactly two commands, found ${#commands[@]}" >&2
  exit 1
fi
if ! grep -qxF "${commands[1]}" .ci/run; then
  echo "README.md quick start: .ci/run does not call the test command '${commands[1]}'" >&2
  exit 1
fi
read -ra main_job <<< "${commands[0]}"
echo "running the README's main command: ${main_job[*]} (USM_BUILD_DIR=$build USM_REPORT_DIR=$report)"
rm -rf "$report"
set +e
USM_BUILD_DIR="$build" USM_REPORT_DIR="$report" "${main_job[@]}"
rc=$?
set -e
echo "exit status $rc"
[ "$rc" -eq 0 ] || exit 1
test -s "$report/report.md" || { echo "no $report/report.md" >&2; exit 1; }
grep -q '"converged": true' "$report/summary.json" || { echo "$report/summary.json: not converged" >&2; exit 1; }
echo "README main command: ok"
