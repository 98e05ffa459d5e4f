usm_add_test(test_fem_planar SOURCES test_planar.cpp test_polynomials.cpp LIBS usm_fem_planar usm_reduced usm_common LABEL fem TIMEOUT 300)
# the unit tests of the model's internal rooms (fem/planar/src/*.h)
target_include_directories(test_fem_planar PRIVATE ${CMAKE_SOURCE_DIR}/fem/planar/src)
# the one FE driver (fem/planar/src/study_runs.cpp) and the defects of the two it replaced
usm_add_test(test_fe_studies SOURCES test_fe_studies.cpp LIBS usm_fem_planar usm_common LABEL fem TIMEOUT 300)
