# Tests of the annular contact model (label fem): harmonic free frequencies against the modal
# model, axial force balance, Coulomb bound, all-slip torque, power balance.
usm_add_test(test_annular SOURCES test_annular.cpp LIBS usm_fem_annular LABEL fem TIMEOUT 400)
# The slender limit: a narrow free strip on the planar foundation at growing radius against the
# planar FE model in plane stress (zone, alpha, stall force)
usm_add_test(test_annular_slender SOURCES test_annular_slender.cpp LIBS usm_fem_annular usm_fem_planar LABEL fem
             TIMEOUT 240)
# mpirun -np 2 (harmonics distributed round-robin, each rank factorises its own) against one
# process: headline values, zone and torque-speed points equal to 1e-8 relative
if(TARGET usm-fem AND TARGET usm-regress)
  find_program(MPIEXEC_PROGRAM NAMES mpirun mpiexec)
  set(annular_out ${CMAKE_CURRENT_BINARY_DIR}/out)
  set(annular_small --set models.fem.cells_per_wavelength=16 --set models.fem.stator_cells_through_height=4
      --set models.fem.annular.harmonics=4 --set models.fem.speed_force_points=8 --quiet)
  set(runs ${CMAKE_SOURCE_DIR}/tests/support/program_runs.sh)
  # also with F_T fed back (three compliance blocks per harmonic broadcast, the fixed point per point)
  foreach(feedback false true)
    add_test(NAME annular_mpirun_np2_matches_np1_feedback_${feedback} COMMAND bash ${runs} mpi_matches
      ${annular_out}/feedback_${feedback} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_consistency.json
      $<TARGET_FILE:usm-regress> ${MPIEXEC_PROGRAM} -- $<TARGET_FILE:usm-fem> ${USM_SCENE_DIR}/annular.json ${annular_small}
      --set models.fem.annular.tangential_feedback=${feedback})
    set_tests_properties(annular_mpirun_np2_matches_np1_feedback_${feedback} PROPERTIES LABELS "fem" TIMEOUT 300
      ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1")
  endforeach()
endif()
# The 3D sector's cost (issue 14, on paper with a measured extrapolation): a benchmark run by hand,
# also under mpirun -np 2; not a test
add_executable(bench_sector_3d sector_benchmark.cpp)
target_link_libraries(bench_sector_3d usm_common)
target_compile_definitions(bench_sector_3d PRIVATE USM_SCENE_DIR="${USM_SCENE_DIR}")
DEAL_II_SETUP_TARGET(bench_sector_3d RELEASE)
# F_T fed back to the stator (issue 14): tangential compliances, the fixed point, nothing changed without it
usm_add_test(test_annular_feedback SOURCES test_annular_feedback.cpp LIBS usm_fem_annular LABEL fem TIMEOUT 400)
