# The deal.II models. Each part is a library of its own (modal analyses, planar steady contact);
# the program usm-fem sits on top of them.
foreach(part modal planar annular)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/app/CMakeLists.txt)
  add_subdirectory(app)
endif()
