usm_add_test(test_scene SOURCES test_scene.cpp LIBS usm_common LABEL unit)
usm_add_test(test_convergence SOURCES test_convergence.cpp LIBS usm_common LABEL unit)
usm_add_test(test_beam_theories SOURCES test_beam_theories.cpp LIBS usm_common LABEL unit)
