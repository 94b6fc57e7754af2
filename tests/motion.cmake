# Motion-layer tests (core DMP, potentials, io, motion CLI).
surgauto_add_test(test_fp_tripwire SOURCES unit/test_fp_tripwire.cpp LIBS surgauto::core)
surgauto_add_test(test_dmp SOURCES unit/test_dmp.cpp LIBS surgauto::core)
surgauto_add_test(test_potentials SOURCES unit/test_potentials.cpp LIBS surgauto::core)
