# The closed loop in the physics world (MuJoCo), the only world there is: the goldens
# (Golden.Regenerated*, compilers.run.*), the regressions and the task scenarios all run on it;
# here what is particular to it. A run is a function of its scenario: two processes write the same
# session and outputs bytes (and tracing the rings changes none of them).
if(TARGET surgauto_sim)
  add_test(NAME physics.determinism
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:surgauto> -DWORK=${PROJECT_BINARY_DIR}/physics-determinism
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/fixtures/tasks/peg_and_ring/scenarios/drop.yaml
                   -P ${CMAKE_CURRENT_LIST_DIR}/physics_determinism.cmake)
endif()
