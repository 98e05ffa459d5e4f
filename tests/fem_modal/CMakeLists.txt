# Tests of the FE modal models (label fem); the timing printout is a plain program, not a test.
# 30-60 s alone; 165 s measured beside the MPI regression test on the shared 2 cores
usm_add_test(test_fem_modal SOURCES test_fem_modal.cpp LIBS usm_fem_modal LABEL fem TIMEOUT 400)
# test_dispersion also renders the report's dispersion table (usm_compare)
usm_add_test(test_dispersion SOURCES test_dispersion.cpp LIBS usm_fem_modal usm_compare LABEL fem TIMEOUT 180)
add_executable(bench_fem_modal modal_benchmark.cpp)
target_link_libraries(bench_fem_modal usm_fem_modal)
target_compile_definitions(bench_fem_modal PRIVATE USM_SCENE_DIR="${USM_SCENE_DIR}")
