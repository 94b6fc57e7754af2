# The closed loop in the physics world (MuJoCo): surgauto run's default, so the goldens
# (Golden.Regenerated*, compilers.run.*), the regressions and the task scenarios all run on it;
# here what is particular to it. A run is a function of its scenario: two processes write the same
# session and outputs bytes (and tracing the rings changes none of them).
if(TARGET surgauto_sim)
  add_test(NAME physics.determinism
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:surgauto> -DWORK=${PROJECT_BINARY_DIR}/physics-determinism
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/fixtures/tasks/peg_and_ring/scenarios/drop.yaml
                   -P ${CMAKE_CURRENT_LIST_DIR}/physics_determinism.cmake)
  add_test(NAME cli.run.bad_world COMMAND ${CMAKE_CURRENT_LIST_DIR}/expect_exit.sh 2 "--world must be physics or kinematic, got 'nonsense'"
           $<TARGET_FILE:surgauto> run --world nonsense --quiet --out ${PROJECT_BINARY_DIR}/cli-run-bad-world)
  # The kinematic world stays selectable: the paper scenario on it.
  add_test(NAME cli.run.kinematic COMMAND surgauto run --world kinematic --quiet --out ${PROJECT_BINARY_DIR}/cli-run-kinematic)
endif()
