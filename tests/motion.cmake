# Motion-layer tests (core DMP, potentials, io).
surgauto_add_test(test_fp_tripwire SOURCES unit/test_fp_tripwire.cpp LIBS surgauto::core)
