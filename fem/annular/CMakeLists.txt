# usm_fem_annular: the annular contact model (issue 14) on the modal model's harmonic operator.
add_library(usm_fem_annular STATIC src/compliance.cc src/normal.cpp src/tangential.cpp src/coupled.cpp src/model.cpp src/study.cpp)
target_include_directories(usm_fem_annular PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_options(usm_fem_annular PRIVATE ${USM_WARNINGS})
# DEAL_II_SETUP_TARGET links with the plain signature; so does this target.
target_link_libraries(usm_fem_annular usm_fem_modal usm_common Eigen3::Eigen)
DEAL_II_SETUP_TARGET(usm_fem_annular RELEASE)
