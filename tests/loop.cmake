# The closed loop (needs every adapter): the paper's protocol, golden sessions, replay, safety.
if(TARGET surgauto_knowledge AND TARGET surgauto_robot AND TARGET surgauto_camera)
  surgauto_add_test(test_loop_protocol SOURCES unit/test_loop_protocol.cpp LIBS surgauto_harness_lib)
  surgauto_add_test(test_loop_replay SOURCES unit/test_loop_replay.cpp LIBS surgauto_harness_lib)

  # The same replay built at -O0 must give the same bytes as the -O2 program (-ffp-contract=off,
  # no fast-math). core is compiled into the executable at -O0, so its objects win over the
  # archive's.
  get_target_property(_core_sources surgauto_core SOURCES)
  set(_core_O0 "")
  foreach(s ${_core_sources})
    list(APPEND _core_O0 ${PROJECT_SOURCE_DIR}/core/${s})
  endforeach()
  add_executable(surgauto_replay_O0 ${PROJECT_SOURCE_DIR}/tests/support/replay_main.cpp
                 ${PROJECT_SOURCE_DIR}/harness/src/replay.cpp ${PROJECT_SOURCE_DIR}/harness/src/session.cpp ${_core_O0})
  target_include_directories(surgauto_replay_O0 PRIVATE ${PROJECT_SOURCE_DIR}/harness/src ${PROJECT_SOURCE_DIR}/core/include)
  target_link_libraries(surgauto_replay_O0 PRIVATE surgauto::knowledge surgauto::io surgauto::fp_rules
                        SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared PkgConfig::ZSTD)
  target_compile_options(surgauto_replay_O0 PRIVATE -O0 -fno-exceptions)
  set_source_files_properties(${PROJECT_SOURCE_DIR}/harness/src/replay.cpp ${PROJECT_SOURCE_DIR}/harness/src/session.cpp
                              ${PROJECT_SOURCE_DIR}/tests/support/replay_main.cpp
                              TARGET_DIRECTORY surgauto_replay_O0 PROPERTIES COMPILE_OPTIONS "-fexceptions")
  foreach(name paper drop moved)
    add_test(NAME replay.O0_vs_O2.${name}
             COMMAND ${CMAKE_COMMAND} -DO0=$<TARGET_FILE:surgauto_replay_O0> -DO2=$<TARGET_FILE:surgauto>
                     -DSESSION=${SURGAUTO_FIXTURES_DIR}/sessions/${name}.session.txt.zst
                     -DGOLDEN=${SURGAUTO_FIXTURES_DIR}/sessions/${name}.outputs.txt.zst
                     -DWORK=${PROJECT_BINARY_DIR}/replay-${name} -P ${CMAKE_CURRENT_SOURCE_DIR}/support/compare_replays.cmake)
  endforeach()
endif()

# A short Monte Carlo run (randomised layouts, orders and faults); the long one is on demand:
#   build/harness/surgauto montecarlo --episodes 1000 --seed 1 --out mc.json
if(TARGET surgauto_knowledge AND TARGET surgauto_robot AND TARGET surgauto_camera)
  add_test(NAME montecarlo.smoke COMMAND surgauto montecarlo --episodes 3 --seed 7 --quiet)
  set_tests_properties(montecarlo.smoke PROPERTIES TIMEOUT 600)
endif()
