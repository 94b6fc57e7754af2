# Core-level tests that need no camera or robot adapter: the controller's parts and their
# contract (phases, holds, limits, time base), settings as text, pose conversions, and the tick
# path's undefined symbols.
surgauto_add_test(test_pose SOURCES unit/test_pose.cpp LIBS surgauto::core)
surgauto_add_test(test_safety_filter SOURCES unit/test_safety_filter.cpp LIBS surgauto::core)
surgauto_add_test(test_phase_table SOURCES unit/test_phase_table.cpp LIBS surgauto::core)
surgauto_add_test(test_settings SOURCES unit/test_settings.cpp LIBS surgauto::io)
if(TARGET surgauto_config AND TARGET surgauto_session)
  surgauto_add_test(test_controller SOURCES unit/test_controller.cpp LIBS surgauto::config surgauto::session)
  surgauto_add_test(test_session SOURCES unit/test_session.cpp LIBS surgauto::config surgauto::session)
  # The executor's units on a hand-written world (tests/support/core_world_fixture.hpp).
  surgauto_add_test(test_grasp_target SOURCES unit/test_grasp_target.cpp LIBS surgauto::config)
  surgauto_add_test(test_settle_judge SOURCES unit/test_settle_judge.cpp LIBS surgauto::config)
  surgauto_add_test(test_motion_plan SOURCES unit/test_motion_plan.cpp LIBS surgauto::config)
endif()
find_program(SURGAUTO_NM NAMES nm)
if(SURGAUTO_NM AND NOT SURGAUTO_SANITIZED)
  add_test(NAME core.symbols COMMAND ${CMAKE_COMMAND} -DNM=${SURGAUTO_NM} -DLIB=$<TARGET_FILE:surgauto_core>
           -P ${CMAKE_CURRENT_SOURCE_DIR}/core_symbols.cmake)
endif()

# Fuzz targets (tests/fuzz/fuzz.cmake: libFuzzer with -DSURGAUTO_FUZZ=ON and clang, else a replay
# CTest <name>.replay): the io decoders, the session files, the board, and Controller::step.
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.cmake)
set(_dict ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/dict)
surgauto_add_fuzz(fuzz_settings SOURCES fuzz/fuzz_settings.cpp LIBS surgauto::io
  CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/settings MUTATIONS 20000 DICT ${_dict}/settings.dict)
surgauto_add_fuzz(fuzz_dmp SOURCES fuzz/fuzz_dmp.cpp LIBS surgauto::io
  CORPUS ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/dmps/MoveAndGrasp.dmp.json ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/dmps/CarryAndLeave.dmp.json
  ${SURGAUTO_FIXTURES_DIR}/fuzz/dmp MUTATIONS 20000 DICT ${_dict}/dmp.dict)
surgauto_add_fuzz(fuzz_demo_csv SOURCES fuzz/fuzz_demo_csv.cpp LIBS surgauto::io
  CORPUS ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/demos/MoveAndGrasp/demo_01.csv ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/demos/CarryAndLeave/demo_01.csv
  ${SURGAUTO_FIXTURES_DIR}/fuzz/demo_csv MUTATIONS 20000 DICT ${_dict}/demo_csv.dict)
if(TARGET surgauto_scene)
  surgauto_add_fuzz(fuzz_board SOURCES fuzz/fuzz_board.cpp LIBS surgauto::scene
    CORPUS ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/scenes/paper.yaml ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/scenarios/drop.yaml
    ${SURGAUTO_FIXTURES_DIR}/fuzz/board MUTATIONS 10000
    DICT ${_dict}/yaml.dict)
endif()
if(TARGET surgauto_session)
  surgauto_add_fuzz(fuzz_session SOURCES fuzz/fuzz_session.cpp LIBS surgauto::session
    CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/session MUTATIONS 3000 DICT ${_dict}/session.dict)
  surgauto_add_fuzz(fuzz_session_zst SOURCES fuzz/fuzz_session.cpp LIBS surgauto::session
    CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/session_zst MUTATIONS 3000 DICT ${_dict}/session_zst.dict)
  target_compile_definitions(fuzz_session_zst PRIVATE SURGAUTO_FUZZ_ZSTD=1)
endif()
if(TARGET surgauto_config)
  # Allocations in step(): the AllocGuard of tests/support in a plain build; under libFuzzer
  # (AddressSanitizer owns malloc) the sanitizer's malloc hook counts them instead.
  if(SURGAUTO_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    set(_controller_libs surgauto::config)
  else()
    set(_controller_libs surgauto::config surgauto_test_support)
  endif()
  surgauto_add_fuzz(fuzz_controller SOURCES fuzz/fuzz_controller.cpp LIBS ${_controller_libs}
    CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/controller MUTATIONS 2000)
  target_include_directories(fuzz_controller PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  if(SURGAUTO_SANITIZE AND SURGAUTO_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    # As the core (core/CMakeLists.txt): Eigen's loops instantiated here are the ones the linker
    # keeps for the core too. Edge coverage stays; the target's byte decoding needs no magic values.
    target_compile_options(fuzz_controller PRIVATE -fno-sanitize-coverage=trace-cmp)
  endif()
endif()
