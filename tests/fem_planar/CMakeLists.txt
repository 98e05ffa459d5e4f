usm_add_test(test_fem_planar SOURCES test_planar.cpp LIBS usm_fem_planar usm_reduced usm_common LABEL fem TIMEOUT 300)
