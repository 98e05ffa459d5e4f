#!/usr/bin/env bash
# Program runs of the regression and MPI-consistency tests, with every path and option passed as
# an argument vector (never spliced into a shell command line):
#   program_runs.sh regression   OUT BASELINE REGRESS -- PROGRAM ARGS...
#       PROGRAM ARGS... --out OUT, then REGRESS OUT/summary.json BASELINE
#   program_runs.sh mpi_matches  OUT TEMPLATE REGRESS MPIEXEC -- PROGRAM ARGS...
#       PROGRAM ARGS... on one process and under MPIEXEC -np 2, the -np 2 summary must say 2
#       processes, and REGRESS compares it with the one-process values filled into TEMPLATE
#   program_runs.sh not_converged OUT -- PROGRAM ARGS...
#       exit status 2, the summary marked not converged and no zone (b_m) in it
set -uo pipefail
mode=$1
shift
fail() { echo "FAIL [$mode]: $*" >&2; exit 1; }
case $mode in
  regression)
    out=$1 baseline=$2 regress=$3
    shift 3; [ "${1-}" = "--" ] && shift
    "$@" --out "$out" || fail "$(basename "$1") exited $?"
    "$regress" "$out/summary.json" "$baseline" || fail "against $baseline"
    ;;
  mpi_matches)
    out=$1 template=$2 regress=$3 mpiexec=$4
    shift 4; [ "${1-}" = "--" ] && shift
    "$@" --out "$out/np1" || fail "one process: $(basename "$1") exited $?"
    "$mpiexec" -np 2 "$@" --out "$out/np2" || fail "mpiexec -np 2: $(basename "$1") exited $?"
    grep -q '"mpi_processes": 2' "$out/np2/summary.json" || fail "the -np 2 summary does not say 2 processes"
    cp "$template" "$out/np1/consistency.json" || fail "cannot copy $template"
    "$regress" "$out/np1/summary.json" "$out/np1/consistency.json" --update || fail "filling the template"
    "$regress" "$out/np2/summary.json" "$out/np1/consistency.json" || fail "-np 2 differs from -np 1"
    ;;
  not_converged)
    out=$1
    shift 1; [ "${1-}" = "--" ] && shift
    "$@" --out "$out"
    rc=$?
    [ "$rc" -eq 2 ] || fail "exit $rc, expected 2"
    grep -q '"converged": false' "$out/summary.json" || fail "summary not marked not converged"
    ! grep -q '"b_m"' "$out/summary.json" || fail "a converged-looking zone in the summary"
    ;;
  *)
    fail "unknown mode (regression | mpi_matches | not_converged)"
    ;;
esac
echo "ok: $mode"
