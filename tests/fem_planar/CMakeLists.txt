# The planar FE model's tests, one small program per stage (as the deal.II test suite does), the
# shared scenes and helpers in planar_fixtures.hpp
foreach(stage bodies normal_contact stick_slip stick_transition power_balance continuation)
  set(sources test_planar_${stage}.cpp)
  if(stage STREQUAL bodies)
    # unit tests of internal rooms (fem/planar/src/polynomials.h, solve_state.h)
    list(APPEND sources test_polynomials.cpp test_solve_state.cpp)
  endif()
  usm_add_test(test_planar_${stage} SOURCES ${sources} LIBS usm_fem_planar usm_reduced usm_common LABEL fem TIMEOUT 300)
endforeach()
target_include_directories(test_planar_bodies PRIVATE ${CMAKE_SOURCE_DIR}/fem/planar/src)
# find_turning_points (fem/planar/src/planar_model.h) on traces made up here
target_include_directories(test_planar_continuation PRIVATE ${CMAKE_SOURCE_DIR}/fem/planar/src)
# the stiff strip's sweep is calibrated to the beam's free frequency (fem/modal)
target_link_libraries(test_planar_continuation PRIVATE usm_fem_modal)
# the one FE driver (fem/planar/src/study_runs.cpp) and the defects of the two it replaced
usm_add_test(test_fe_studies SOURCES test_fe_studies.cpp LIBS usm_fem_planar usm_common LABEL fem TIMEOUT 300)
# The Newton Jacobian with stick/slip and F_T fed back (issue 11, "Speed"): the test includes the
# model's class header (deal.II), so it is set up as a deal.II target, with the plain signature
add_executable(test_jacobian test_jacobian.cpp)
target_link_libraries(test_jacobian usm_fem_planar usm_fem_modal usm_common Boost::unit_test_framework)
target_compile_definitions(test_jacobian PRIVATE BOOST_TEST_DYN_LINK USM_SCENE_DIR="${USM_SCENE_DIR}")
target_include_directories(test_jacobian PRIVATE ${CMAKE_SOURCE_DIR}/fem/planar/src)
DEAL_II_SETUP_TARGET(test_jacobian RELEASE)
add_test(NAME test_jacobian COMMAND test_jacobian)
set_tests_properties(test_jacobian PROPERTIES LABELS fem TIMEOUT 300)
# The mesh grading (models.fem.contact_half_cell_fraction, stator_top_cell_ratio): off bit for bit,
# on face to face and within the discretisation error; includes the model's class header (deal.II)
add_executable(test_planar_grading test_planar_grading.cpp)
target_link_libraries(test_planar_grading usm_fem_planar usm_fem_modal usm_reduced usm_common Boost::unit_test_framework)
target_compile_definitions(test_planar_grading PRIVATE BOOST_TEST_DYN_LINK USM_SCENE_DIR="${USM_SCENE_DIR}")
target_include_directories(test_planar_grading PRIVATE ${CMAKE_SOURCE_DIR}/fem/planar/src)
DEAL_II_SETUP_TARGET(test_planar_grading RELEASE)
add_test(NAME test_planar_grading COMMAND test_planar_grading)
set_tests_properties(test_planar_grading PROPERTIES LABELS fem TIMEOUT 300)
# the measurement driver of docs/x_grading.md (not a test)
add_executable(x_grading_probe ${CMAKE_SOURCE_DIR}/docs/x_grading/probe.cpp)
target_link_libraries(x_grading_probe usm_fem_planar usm_fem_modal usm_common)
DEAL_II_SETUP_TARGET(x_grading_probe RELEASE)
