#!/usr/bin/env bash
# Program-level checks of the reliability contract (issue 12), one CTest test per defect class:
#   program_checks.sh BIN_DIR SCENE_DIR WORK_DIR CASE
# Each case prints what it checks and exits non-zero on the first violation. Programs are started
# with argument vectors ("$@" below); no data is ever handed to a shell as a command line.
set -uo pipefail
bin=$1 scenes=$2 work=$3 case=$4
ref=$scenes/reference.json
reg=$scenes/regression.json
rm -rf "$work"
mkdir -p "$work"
cd "$work" || exit 1

fail() { echo "FAIL [$case]: $*" >&2; exit 1; }

# expect STATUS PATTERN PROGRAM ARGS...: exit status STATUS and stderr matching PATTERN (ERE)
expect() {
  local want=$1 pattern=$2
  shift 2
  "$@" >stdout.txt 2>stderr.txt
  local rc=$?
  [ "$rc" -eq "$want" ] || fail "$(basename "$1") ${*:2}: exit $rc, expected $want; stderr: $(head -c 600 stderr.txt)"
  if [ -n "$pattern" ]; then
    grep -Eq -- "$pattern" stderr.txt || fail "$(basename "$1") ${*:2}: stderr lacks /$pattern/: $(head -c 600 stderr.txt)"
  fi
  echo "ok: exit $rc: $(basename "$1") ${*:2}"
}

# a scene derived from one of ours: mutate.py-free, by sed on the JSON text
derive() { # derive SOURCE TARGET SED_EXPRESSION
  sed -e "$3" "$1" >"$2"
}

programs=(usm-reduced usm-fem usm-compare)

case $case in
  shell_injection)
    # an --out path with quotes: plots are drawn, nothing is executed
    expect 0 "" "$bin/usm-reduced" "$ref" --study normal_contact --quiet --out "out/x'; touch PWNED; '"
    [ ! -e PWNED ] || fail "a quote in --out ran a command (PWNED exists)"
    [ -s "out/x'; touch PWNED; '/normal_force.png" ] || fail "no plot in the quoted output folder"
    ls "out/x'; touch PWNED; '" | grep -Eq '\.(gp|dat)$|tmp' && fail "plot scratch left in the output folder"
    # a scene name that would leave --out, or carry a quote, is rejected naming the key and the file
    derive "$ref" escape.json 's#"name": "reference"#"name": "../../escape"#'
    expect 1 "escape.json: key 'name'" "$bin/usm-reduced" escape.json --quiet
    derive "$ref" quote.json "s#\"name\": \"reference\"#\"name\": \"x'; touch PWNED2; '\"#"
    expect 1 "quote.json: key 'name'" "$bin/usm-reduced" quote.json --quiet
    [ ! -e PWNED2 ] && [ ! -e ../escape ] || fail "a scene name wrote outside --out or ran a command"
    ;;

  regress_baseline)
    expect 0 "" "$bin/usm-reduced" "$reg" --study normal_contact --quiet --out run
    echo '{}' >empty.json
    expect 1 "empty.json: key 'quantities'" "$bin/usm-regress" run/summary.json empty.json
    echo '{"quantities": []}' >none.json
    expect 1 "none.json: key 'quantities': no quantity" "$bin/usm-regress" run/summary.json none.json
    echo '{"quantitites": [{"pointer": "/normal_contact/c_m", "value": 1, "relative_tolerance": 1}]}' >typo.json
    expect 1 "typo.json: key 'quantitites': unknown key" "$bin/usm-regress" run/summary.json typo.json
    echo '{"quantities": [{"pointer": "/normal_contact/c_m", "value": 1, "relative_tolerance": -1}]}' >negative.json
    expect 1 "negative.json: quantities\[0\] \(/normal_contact/c_m\): 'relative_tolerance' must be a finite number >= 0" \
      "$bin/usm-regress" run/summary.json negative.json
    echo '{"quantities": [{"pointer": "/normal_contact/c_m", "value": 1, "relative_tolernce": 1}]}' >entry.json
    expect 1 "entry.json: quantities\[0\]: unknown key 'relative_tolernce'" "$bin/usm-regress" run/summary.json entry.json
    # a baselined key the summary lacks: the check fails (2) and --update refuses to rewrite
    echo '{"quantities": [{"pointer": "/normal_contact/c_m", "value": 1, "relative_tolerance": 1e-6},
                          {"pointer": "/normal_contact/no_such_key", "value": 1, "relative_tolerance": 1}]}' >missing.json
    cp missing.json missing.orig
    expect 2 "no_such_key: missing" "$bin/usm-regress" run/summary.json missing.json
    expect 2 "not updated" "$bin/usm-regress" run/summary.json missing.json --update
    cmp -s missing.json missing.orig || fail "--update rewrote a baseline whose key the summary lacks"
    # a moved value fails with 2
    echo '{"quantities": [{"pointer": "/normal_contact/c_m", "value": 1, "relative_tolerance": 1e-6}]}' >moved.json
    expect 2 "FAIL /normal_contact/c_m" "$bin/usm-regress" run/summary.json moved.json
    ;;

  exit_status)
    # 1: command-line errors and bad scenes, every program (CLI11's own codes never leak out)
    for p in "${programs[@]}"; do
      expect 1 "File does not exist" "$bin/$p" no_such_scene.json
      expect 1 "directory" "$bin/$p" "$work"
      expect 1 "--set" "$bin/$p" "$ref" --set
      expect 1 "--bogus" "$bin/$p" "$ref" --bogus
      expect 1 "reference.json: key 'motor.axial_force_n' \(set by --set\)" "$bin/$p" "$ref" --set motor.axial_force_n=1e400
    done
    expect 1 "File does not exist" "$bin/usm-regress" no_summary.json no_baseline.json
    echo "{}" >some.json
    expect 1 "--bogus" "$bin/usm-regress" some.json some.json --bogus
    # a number JSON cannot hold, inside the file: names the key and the file
    derive "$ref" overflow.json 's#"axial_force_n": 900#"axial_force_n": 1e400#'
    expect 1 "overflow.json: not valid JSON: key 'motor.axial_force_n': number overflow" "$bin/usm-reduced" overflow.json
    # 0: --help
    for p in "${programs[@]}" usm-regress; do expect 0 "" "$bin/$p" --help; done
    # 2: non-convergence, every model program
    expect 2 "did not converge" "$bin/usm-reduced" "$reg" --study normal_contact --quiet --out nc_reduced \
      --set models.reduced.max_iterations=1
    expect 2 "did not converge" "$bin/usm-fem" "$reg" --study normal_contact --quiet --out nc_fem \
      --set models.fem.max_iterations=1
    grep -q '"converged": false' nc_fem/summary.json || fail "usm-fem: failure summary lacks converged false"
    # 3: I/O failure (the output folder lies below a plain file), also from inside a study
    echo plain >plain_file
    expect 3 "plain_file" "$bin/usm-reduced" "$reg" --study normal_contact --quiet --out plain_file/out
    expect 3 "plain_file" "$bin/usm-fem" "$reg" --study normal_contact --quiet --out plain_file/out
    ;;

  failed_fem_is_null)
    # a non-converged FE run: absent values (null, "—" with the reason), never zeros
    expect 2 "did not converge" "$bin/usm-compare" "$reg" --study normal_contact --quiet --out cmp \
      --set models.fem.max_iterations=1
    python3 - cmp/summary.json <<'EOF' || fail "FE values of a failed run are not null"
import json, sys
s = json.load(open(sys.argv[1]))
nc = s["scenes"][0]["models"]["fem"]["normal_contact"]
assert nc["converged"] is False, nc
for k in ("alpha", "b_m", "c_m", "moment_amplitude_n", "stator_amplitude_m"):
    assert nc[k] is None, (k, nc[k])
EOF
    grep -q "not computed" cmp/report.md || fail "report.md does not say what was not computed"
    grep -Eq "fem .normal_contact.: not computed" cmp/report.md || fail "report.md lacks the FE failure reason"
    grep -E "^\| contact fraction alpha" cmp/report.md | grep -q -- "-100.00 %" && fail "report shows -100 % for a failed FE"
    echo "ok: failed FE run shown as null / —"
    ;;

  admissibility)
    # converged-looking nonsense at accepted extremes is reported as not converged (2), with the reason
    expect 2 "not admissible|did not converge" "$bin/usm-reduced" "$reg" --study normal_contact --quiet --out a1 \
      --set motor.axial_force_n=9e29
    expect 2 "Coulomb bound|not admissible|did not converge" "$bin/usm-reduced" "$reg" --study normal_contact --quiet \
      --out a2 --set motor.axial_force_n=1e-10
    expect 2 "not admissible" "$bin/usm-fem" "$reg" --study normal_contact --quiet --out a3 --set motor.axial_force_n=1e20
    for d in a1 a2 a3; do
      grep -q '"converged": false' $d/summary.json || fail "$d/summary.json does not say converged false"
      if grep -q '"b_m"' $d/summary.json; then fail "$d/summary.json carries a converged-looking b_m"; fi
    done
    echo "ok: extremes refused"
    ;;

  output_debris)
    # a failed FE study leaves only its failure summary and the inputs: no CSV, PNG or VTU
    expect 2 "" "$bin/usm-fem" "$reg" --study normal_contact --quiet --out f1 --set models.fem.max_iterations=1
    extra=$(ls f1 | grep -vx -e summary.json -e scene.json)
    [ -z "$extra" ] || fail "failed FE study left: $extra"
    # a converged FE solve that fails its admissibility check takes back its VTU and CSV too
    expect 2 "not admissible" "$bin/usm-fem" "$reg" --study normal_contact --quiet --out f3 --set motor.axial_force_n=1e20
    extra=$(ls -a f3 | grep -vx -e . -e .. -e summary.json -e scene.json)
    [ -z "$extra" ] || fail "inadmissible FE study left: $extra"
    # a failed reduced study takes back its own CSV/PNG
    expect 2 "" "$bin/usm-reduced" "$reg" --study normal_contact --quiet --out f2 --set models.reduced.max_iterations=1
    extra=$(ls f2 | grep -vx summary.json)
    [ -z "$extra" ] || fail "failed reduced study left: $extra"
    # a killed run: no temporary, no plot scratch, and no old summary.json beside the new files
    mkdir -p k && echo '{"converged": true, "stale": true}' >k/summary.json
    timeout -s KILL 3 "$bin/usm-reduced" "$ref" --quiet --out k
    if [ -e k/summary.json ] && grep -q '"stale"' k/summary.json; then fail "an old summary.json survived a rerun"; fi
    leftovers=$(ls -a k | grep -E 'tmp|\.gp$|\.dat$')
    [ -z "$leftovers" ] || fail "a killed run left: $leftovers"
    echo "ok: no debris"
    ;;

  smaller)
    # duplicate keys rejected
    derive "$ref" dup.json 's#"name": "reference",#"name": "reference", "name": "other",#'
    expect 1 "dup.json: key 'name': given twice" "$bin/usm-reduced" dup.json
    # a huge integer reported as written, not as -1
    expect 1 "motor.n_waves' \(set by --set\): value 18446744073709551615 out of range" \
      "$bin/usm-reduced" "$ref" --set motor.n_waves=18446744073709551615
    # an override that replaces a section names itself
    expect 1 "key 'motor' \(set by --set\): 'motor' is a section" "$bin/usm-reduced" "$ref" --set motor=3
    # a study the program does not compute
    expect 1 "usm-fem does not compute this study" "$bin/usm-fem" "$ref" --study alpha_vs_amplitude
    expect 1 "usm-reduced does not compute this study" "$bin/usm-reduced" "$ref" --study modal
    # two scenes of one name in usm-compare
    expect 1 "key 'name': 'regression' is also the name" "$bin/usm-compare" "$reg" "$reg" --quiet --out twice
    # the contract's modal.f_free_hz from the reduced model
    expect 0 "" "$bin/usm-reduced" "$reg" --study reference_state --quiet --out rs
    python3 -c "import json,sys; m=json.load(open('rs/summary.json'))['modal']; assert m['f_free_hz'] > 0, m" ||
      fail "usm-reduced summary lacks modal.f_free_hz"
    ;;

  reference_state_definition)
    # App. B's reference state is one definition for every model and program: rigid rotor, elastic
    # layer, the reference frequency. usm-fem on a flexible-rotor scene at another frequency must
    # give the same reference state as on the rigid scene at the reference frequency.
    small=(--study reference_state --quiet --set models.fem.cells_per_wavelength=64)
    expect 0 "" "$bin/usm-fem" "$reg" "${small[@]}" --out rigid
    expect 0 "" "$bin/usm-fem" "$reg" "${small[@]}" --out flexible --set motor.rotor.rigid=false \
      --set operating_point.frequency_hz=43000
    echo '{"quantities": [{"pointer": "/reference_state/c_star_m", "value": 0, "relative_tolerance": 1e-9},
                          {"pointer": "/reference_state/w_s_at_c_star_m", "value": 0, "relative_tolerance": 1e-9}]}' >ref.json
    expect 0 "" "$bin/usm-regress" rigid/summary.json ref.json --update
    expect 0 "" "$bin/usm-regress" flexible/summary.json ref.json
    ;;

  modulus_calibration)
    # models.fem.modulus_calibration = free_frequency reaches the planar FE studies: the run equals
    # an uncalibrated run at the factor it reports
    small=(--study normal_contact --quiet --set models.fem.cells_per_wavelength=64)
    expect 0 "" "$bin/usm-fem" "$scenes/calibrated.json" "${small[@]}" --out calibrated
    factor=$(python3 -c "import json; print(repr(json.load(open('calibrated/summary.json'))['modulus_calibration']['calibrated_modulus_factor']))")
    python3 -c "import sys; f = float(sys.argv[1]); sys.exit(0 if f != 0.3 else 1)" "$factor" || fail "factor not calibrated: $factor"
    expect 0 "" "$bin/usm-fem" "$scenes/calibrated.json" "${small[@]}" --out plain \
      --set models.fem.modulus_calibration=none --set motor.stator.modulus_factor="$factor"
    echo '{"quantities": [{"pointer": "/normal_contact/c_m", "value": 0, "relative_tolerance": 1e-12},
                          {"pointer": "/normal_contact/moment_amplitude_n", "value": 0, "relative_tolerance": 1e-12}]}' >cal.json
    expect 0 "" "$bin/usm-regress" plain/summary.json cal.json --update
    expect 0 "" "$bin/usm-regress" calibrated/summary.json cal.json
    echo "ok: calibrated factor $factor used by the planar study"
    ;;

  quiet_modal)
    # --quiet: no progress lines on stderr, modal analyses included
    expect 0 "" "$bin/usm-fem" "$reg" --set 'studies.modal={"n_eigenvalues": 2}' --study modal --quiet --out q
    [ ! -s stderr.txt ] || fail "--quiet printed: $(head -c 300 stderr.txt)"
    ;;

  one_fe_driver)
    # usm-fem and usm-compare compute the FE studies with one function each (issue 13): the same
    # normal contact and App. B reference state, one name per quantity (n_dofs), the solver
    # settings recorded in both summaries
    small=(--quiet --set models.fem.cells_per_wavelength=64)
    expect 0 "" "$bin/usm-fem" "$reg" "${small[@]}" --study reference_state --out fem
    expect 0 "" "$bin/usm-compare" "$reg" "${small[@]}" --study normal_contact --out cmp_nc
    expect 0 "" "$bin/usm-compare" "$reg" "${small[@]}" --study reference_state --out cmp_ref
    python3 - fem/summary.json cmp_nc/summary.json cmp_ref/summary.json <<'EOF2' || fail "usm-fem and usm-compare differ"
import json, sys
f = json.load(open(sys.argv[1]))
c = json.load(open(sys.argv[2]))["scenes"][0]["models"]["fem"]
c["reference_state"] = json.load(open(sys.argv[3]))["scenes"][0]["models"]["fem"]["reference_state"]
for k, v in f["normal_contact"].items():
    assert k in c["normal_contact"], ("usm-compare lacks normal_contact", k)
    if k not in ("wall_time_s", "assemble_time_s", "solve_time_s"):
        assert c["normal_contact"][k] == v, (k, v, c["normal_contact"][k])
assert "n_unknowns" not in c["normal_contact"] and "n_dofs" in f["normal_contact"]
for k in ("c_star_m", "w_s_at_c_star_m"):
    assert c["reference_state"][k] == f["reference_state"][k], (k, f["reference_state"][k], c["reference_state"][k])
assert f["solver_settings"] == c["solver_settings"], "solver settings differ"
assert f["solver_settings"]["newton"]["armijo"] == 1e-4
EOF2
    echo "ok: one FE driver, the same results and names in both programs"
    ;;

  fem_program_options)
    # former environment switches are program options: --mesh-cache DIR (USM_MESH_CACHE), --state-trace
    # (USM_STATE_TRACE); no solver reads the environment
    expect 0 "" "$bin/usm-fem" "$reg" --set 'studies.modal={"n_eigenvalues": 2}' --study modal --quiet \
      --mesh-cache "$work/meshes" --out m
    ls "$work"/meshes/*.msh >/dev/null 2>&1 || fail "--mesh-cache: no mesh in $work/meshes"
    expect 0 "states: " "$bin/usm-fem" "$reg" --study speed_force --set models.fem.cells_per_wavelength=64 \
      --set models.fem.speed_force_points=2 --state-trace --out t
    # the phases timed by deal.II's TimerOutput: its table on stderr unless --quiet, the same
    # wall times in summary.json
    grep -q "Total wallclock time elapsed" stderr.txt || fail "usm-fem: no TimerOutput table on stderr"
    expect 1 "mesh-cache" "$bin/usm-reduced" "$reg" --mesh-cache "$work/x" --out r
    echo "ok: --mesh-cache and --state-trace"
    python3 -c "import json; t=json.load(open('t/summary.json'))['phase_wall_time_s']; assert t['planar studies'] > 0, t" ||
      fail "usm-fem: summary.json lacks phase_wall_time_s"
    expect 0 "" "$bin/usm-fem" "$reg" --study speed_force --set models.fem.cells_per_wavelength=64 \
      --set models.fem.speed_force_points=2 --quiet --out q
    ! grep -q "wallclock" stderr.txt || fail "usm-fem --quiet printed the TimerOutput table"
    echo "ok: phase timings"
    ;;

  *) fail "no such case" ;;
esac
echo "[$case] passed"
