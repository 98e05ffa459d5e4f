# The paper's reduced model (Sec. 3): needs Eigen only, plus the shared scene code.
add_library(usm_reduced STATIC
  src/basis.cpp src/normal_contact.cpp src/normal_equations.cpp src/normal_solve.cpp src/tangential_contact.cpp src/operating_point.cpp src/continuation.cpp src/studies.cpp
  src/studies_contact.cpp src/studies_curves.cpp)
target_include_directories(usm_reduced PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(usm_reduced PUBLIC usm_common Eigen3::Eigen)
target_compile_options(usm_reduced PRIVATE ${USM_WARNINGS})

add_executable(usm-reduced app/usm_reduced.cpp)
target_link_libraries(usm-reduced PRIVATE usm_reduced)
target_compile_options(usm-reduced PRIVATE ${USM_WARNINGS})
