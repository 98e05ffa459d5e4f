foreach(t projections normal_contact tangential_contact resonance)
  usm_add_test(test_${t} SOURCES test_${t}.cpp LIBS usm_reduced LABEL unit)
endforeach()
