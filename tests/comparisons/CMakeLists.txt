# Program-level checks: command-line errors, non-convergence, regression baselines, the main job.
set(scene ${USM_SCENE_DIR}/reference.json)
set(regression ${USM_SCENE_DIR}/regression.json)
set(baselines ${CMAKE_SOURCE_DIR}/comparisons/baselines)
set(out ${CMAKE_CURRENT_BINARY_DIR}/out)
set(runs ${CMAKE_SOURCE_DIR}/tests/support/program_runs.sh)

add_test(NAME cli_unknown_override COMMAND usm-reduced ${scene} --set motor.stator.colour=3 --out ${out}/cli1)
set_tests_properties(cli_unknown_override PROPERTIES LABELS unit
  PASS_REGULAR_EXPRESSION "reference.json: key 'motor.stator.colour' \\(set by --set\\): unknown key")
add_test(NAME cli_out_of_range COMMAND usm-reduced ${scene} --set motor.layer.height_m=-1 --out ${out}/cli2)
set_tests_properties(cli_out_of_range PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "motor.layer.height_m.*out of range")
add_test(NAME cli_missing_file COMMAND usm-reduced ${CMAKE_CURRENT_BINARY_DIR}/no_such_scene.json)
set_tests_properties(cli_missing_file PROPERTIES LABELS unit WILL_FAIL TRUE)
add_test(NAME cli_unknown_study COMMAND usm-reduced ${scene} --study dance --out ${out}/cli3)
set_tests_properties(cli_unknown_study PROPERTIES LABELS unit PASS_REGULAR_EXPRESSION "no such study")

# A Newton run limited to one iteration: exit status 2, the study marked not converged, and no
# converged-looking result for it.
add_test(NAME cli_not_converged COMMAND bash ${runs} not_converged ${out}/nc --
  $<TARGET_FILE:usm-reduced> ${scene} --study normal_contact --set models.reduced.max_iterations=1 --quiet)
set_tests_properties(cli_not_converged PROPERTIES LABELS unit)

add_test(NAME regression_reduced COMMAND bash ${runs} regression ${out}/regression_reduced
  ${baselines}/regression_reduced.json $<TARGET_FILE:usm-regress> -- $<TARGET_FILE:usm-reduced> ${regression} --quiet)
set_tests_properties(regression_reduced PROPERTIES LABELS regression TIMEOUT 300)

if(TARGET usm-fem)
  find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec)
  add_test(NAME regression_fem_mpirun=2 COMMAND bash ${runs} regression ${out}/regression_fem
    ${baselines}/regression_fem.json $<TARGET_FILE:usm-regress> -- ${MPIEXEC_PROGRAM} -np 2 $<TARGET_FILE:usm-fem> ${regression})
  set_tests_properties(regression_fem_mpirun=2 PROPERTIES LABELS "regression;fem" TIMEOUT 600
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  # the flexible rotor strip: contact zone, rotor load and no-load speed against their baseline
  add_test(NAME regression_fem_flexible_rotor COMMAND bash ${runs} regression ${out}/regression_fem_flexible
    ${baselines}/regression_fem_flexible.json $<TARGET_FILE:usm-regress> -- $<TARGET_FILE:usm-fem> ${regression}
    --set motor.rotor.rigid=false --set models.fem.cells_per_wavelength=128 --study speed_force
    --set models.fem.speed_force_points=3 --quiet)
  set_tests_properties(regression_fem_flexible_rotor PROPERTIES LABELS "regression;fem" TIMEOUT 600)
  # mpirun -np 2 (rows distributed to PETSc, MUMPS) against one process (UMFPACK): the same
  # contact zone, stick/slip state and speed-force curve to solver tolerance (1e-8 relative)
  add_test(NAME fem_mpirun_np2_matches_np1 COMMAND bash ${runs} mpi_matches ${out}/mpi
    ${CMAKE_CURRENT_SOURCE_DIR}/mpi_consistency.json $<TARGET_FILE:usm-regress> ${MPIEXEC_PROGRAM} --
    $<TARGET_FILE:usm-fem> ${regression} --study speed_force --set models.fem.speed_force_points=3 --quiet)
  set_tests_properties(fem_mpirun_np2_matches_np1 PROPERTIES LABELS "regression;fem" TIMEOUT 600
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
endif()

if(TARGET usm_fem_planar AND TARGET usm_fem_modal)
  usm_add_test(test_error_estimates SOURCES test_error_estimates.cpp LIBS usm_compare LABEL fem TIMEOUT 1200)
endif()

# Reliability contract (issue 12): one program-level test per defect class (tests/program_checks.sh).
set(checks ${CMAKE_SOURCE_DIR}/tests/program_checks.sh)
set(mpi_env "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
foreach(check shell_injection regress_baseline exit_status smaller failed_fem_is_null admissibility output_debris quiet_modal reference_state_definition modulus_calibration one_fe_driver fem_program_options)
  add_test(NAME program_${check} COMMAND ${checks} ${CMAKE_BINARY_DIR}/bin ${USM_SCENE_DIR} ${out}/checks_${check} ${check})
  set_tests_properties(program_${check} PROPERTIES LABELS unit TIMEOUT 300 ENVIRONMENT "${mpi_env}")
endforeach()

# The main job as the README writes it: the quick start's first command, run word for word through
# scripts/bootstrap.sh with this build folder (so that a broken quick start fails CI).
add_test(NAME readme_main_command COMMAND ${CMAKE_SOURCE_DIR}/tests/readme_quickstart.sh
  ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${out}/readme_report)
# the longest test (the full report): started first so that the others run beside it. Its
# timeout is a safety net, not a speed target (that is the report's own timing): the report took
# 891 s alone on one machine whose FE solves were 1.6-1.8 x slower than another's for the same
# code, and about 1.4 x its alone time beside the other tests.
set_tests_properties(readme_main_command PROPERTIES LABELS regression TIMEOUT 2400 COST 10000 ENVIRONMENT "${mpi_env}")

# The harness study "decomposition" (issue 11 §2) on a coarse scene: the chain of scenes, its
# first and last rows against the plain reduced and FE runs, "no change" rows not solved again.
if(TARGET usm_fem_planar AND TARGET usm_fem_modal)
  usm_add_test(test_decomposition SOURCES test_decomposition.cpp LIBS usm_compare LABEL fem TIMEOUT 600)
endif()

# the harness's summary look-ups: a mistyped key throws naming it (issue 13)
usm_add_test(test_harness_support SOURCES test_harness_support.cpp LIBS usm_common nlohmann_json::nlohmann_json LABEL unit TIMEOUT 60)
target_include_directories(test_harness_support PRIVATE ${CMAKE_SOURCE_DIR}/comparisons/src)

# the summary table's verdicts: error bars, grading, turning point against branch end
usm_add_test(test_comparison_table SOURCES test_comparison_table.cpp LIBS usm_compare LABEL unit TIMEOUT 60)
target_include_directories(test_comparison_table PRIVATE ${CMAKE_SOURCE_DIR}/comparisons/src)

# assumption 7 measured (issue 14): the planar scene at a radius, audit items and report from rows
usm_add_test(test_radial_variation SOURCES test_radial_variation.cpp LIBS usm_compare LABEL unit TIMEOUT 60)
# its planar rows solved on a coarse mesh: the calibrated strip's bars (strip + calibration part)
if(TARGET usm_fem_planar AND TARGET usm_fem_modal)
  usm_add_test(test_radial_variation_rows SOURCES test_radial_variation_rows.cpp LIBS usm_compare LABEL fem TIMEOUT 600)
endif()

# the slender limit at a fixed beam (issue 11 §2): the scaled scene holds the beam, the reduced rows
# stay, the FE rows are the FE model's own solves and meet the reduced ones as s^2, bars hold
if(TARGET usm_fem_planar AND TARGET usm_fem_modal)
  usm_add_test(test_slenderness SOURCES test_slenderness.cpp LIBS usm_compare LABEL fem TIMEOUT 600)
endif()
