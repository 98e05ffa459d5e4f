# The planar FE model's tests, one small program per stage (as the deal.II test suite does), the
# shared scenes and helpers in planar_fixtures.hpp
foreach(stage bodies normal_contact stick_slip power_balance continuation)
  set(sources test_planar_${stage}.cpp)
  if(stage STREQUAL bodies)
    list(APPEND sources test_polynomials.cpp) # a unit test of an internal room (fem/planar/src/polynomials.h)
  endif()
  usm_add_test(test_planar_${stage} SOURCES ${sources} LIBS usm_fem_planar usm_reduced usm_common LABEL fem TIMEOUT 300)
endforeach()
target_include_directories(test_planar_bodies PRIVATE ${CMAKE_SOURCE_DIR}/fem/planar/src)
# the one FE driver (fem/planar/src/study_runs.cpp) and the defects of the two it replaced
usm_add_test(test_fe_studies SOURCES test_fe_studies.cpp LIBS usm_fem_planar usm_common LABEL fem TIMEOUT 300)
