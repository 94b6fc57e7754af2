# Physics world tests (adapters/sim, MuJoCo): the world builder, the settings' record, bad input,
# determinism, and that the world is physical (a ring threads, misses, is held and slips).
if(TARGET surgauto_sim)
  surgauto_add_test(test_sim_world SOURCES unit/test_sim_world.cpp LIBS surgauto::sim)
  surgauto_add_test(test_sim_physics SOURCES unit/test_sim_physics.cpp LIBS surgauto::sim)
endif()
if(TARGET surgauto_sim)
  surgauto_add_test(test_sim_arm SOURCES unit/test_sim_arm.cpp LIBS surgauto::sim)
endif()
if(TARGET surgauto_sim)
  surgauto_add_test(test_sim_plant SOURCES unit/test_sim_plant.cpp LIBS surgauto::sim)
endif()
