# The closed loop in the physics world (surgauto run --world physics, MuJoCo): the verdict is the
# physics state's (rings threaded and at rest, MuJoCo's contacts of the robot's geoms), the faults
# are physical (the grip's force falls, a ring is pushed, the fingers close off the tube).
if(TARGET surgauto_sim)
  foreach(t peg_and_ring:paper peg_and_ring:drop peg_and_ring:moved ring_rotation:rotation ring_rotation:rotation-drop
            ring_rotation:rotation-moved)
    string(REPLACE ":" ";" tn ${t})
    list(GET tn 0 task)
    list(GET tn 1 n)
    set(dir ${PROJECT_SOURCE_DIR}/fixtures/tasks/${task})
    add_test(NAME physics.scenario.${task}.${n}
             COMMAND surgauto run ${dir}/scenarios/${n}.yaml --task ${dir} --world physics --quiet --out ${PROJECT_BINARY_DIR}/physics-${task}-${n})
  endforeach()
  # A run is a function of its scenario: two processes write the same session and outputs bytes.
  add_test(NAME physics.determinism
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:surgauto> -DWORK=${PROJECT_BINARY_DIR}/physics-determinism
                   -DSCENARIO=${PROJECT_SOURCE_DIR}/fixtures/tasks/peg_and_ring/scenarios/drop.yaml
                   -P ${CMAKE_CURRENT_LIST_DIR}/physics_determinism.cmake)
  add_test(NAME cli.run.bad_world COMMAND ${CMAKE_CURRENT_LIST_DIR}/expect_exit.sh 2 "--world must be physics or kinematic, got 'nonsense'"
           $<TARGET_FILE:surgauto> run --world nonsense --quiet --out ${PROJECT_BINARY_DIR}/cli-run-bad-world)
endif()
