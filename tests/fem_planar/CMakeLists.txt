usm_add_test(test_fem_planar SOURCES test_planar.cpp test_polynomials.cpp LIBS usm_fem_planar usm_reduced usm_common LABEL fem TIMEOUT 300)
# the unit tests of the model's internal rooms (fem/planar/src/*.h)
target_include_directories(test_fem_planar PRIVATE ${CMAKE_SOURCE_DIR}/fem/planar/src)
# The Newton Jacobian with stick/slip and F_T fed back (issue 11, "Speed"): the test includes the
# model's class header (deal.II), so it is set up as a deal.II target, with the plain signature
add_executable(test_jacobian test_jacobian.cpp)
target_link_libraries(test_jacobian usm_fem_planar usm_fem_modal usm_common Boost::unit_test_framework)
target_compile_definitions(test_jacobian PRIVATE BOOST_TEST_DYN_LINK USM_SCENE_DIR="${USM_SCENE_DIR}")
target_include_directories(test_jacobian PRIVATE ${CMAKE_SOURCE_DIR}/fem/planar/src)
DEAL_II_SETUP_TARGET(test_jacobian RELEASE)
add_test(NAME test_jacobian COMMAND test_jacobian)
set_tests_properties(test_jacobian PROPERTIES LABELS fem TIMEOUT 300)
