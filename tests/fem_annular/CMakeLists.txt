# Tests of the annular contact model (label fem): harmonic free frequencies against the modal
# model, axial force balance, Coulomb bound, all-slip torque, power balance.
usm_add_test(test_annular SOURCES test_annular.cpp LIBS usm_fem_annular LABEL fem TIMEOUT 400)
