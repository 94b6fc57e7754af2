# MCAP tests: the writer's bytes by hand-computed expectations; the export of every golden session
# read back by an independent reader (@mcap/core, installed by scripts/install-mcap-check.sh into
# the build directory; a skip without it); bad input to `surgauto export`.
if(TARGET surgauto_mcap)
  surgauto_add_test(test_mcap_writer SOURCES unit/test_mcap_writer.cpp LIBS surgauto::mcap PkgConfig::ZSTD)
  if(TARGET surgauto_session)
    surgauto_add_test(test_mcap_scene SOURCES unit/test_mcap_scene.cpp LIBS surgauto_harness_lib)
  endif()
endif()
if(TARGET surgauto AND TARGET surgauto_session AND TARGET surgauto_mcap)
  file(GLOB _mcap_sessions CONFIGURE_DEPENDS ${SURGAUTO_FIXTURES_DIR}/tasks/*/sessions/*.session.txt.zst)
  foreach(_session ${_mcap_sessions})
    get_filename_component(_name ${_session} NAME)
    string(REPLACE ".session.txt.zst" "" _name ${_name})
    string(REPLACE ".session.txt.zst" ".outputs.txt.zst" _outputs ${_session})
    add_test(NAME mcap.export.${_name}
      COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap/check_export.sh $<TARGET_FILE:surgauto> ${PROJECT_BINARY_DIR}/mcap-check
              ${_session} ${_outputs} ${CMAKE_CURRENT_BINARY_DIR}/mcap-out)
    set_tests_properties(mcap.export.${_name} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  endforeach()
  # surgauto run --mcap (what ./dev run writes as out/run/run.mcap), the paper scenario on physics.
  add_test(NAME mcap.run.paper
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap/check_run.sh $<TARGET_FILE:surgauto> ${PROJECT_BINARY_DIR}/mcap-check
            ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/scenarios/paper.yaml ${CMAKE_CURRENT_BINARY_DIR}/mcap-run
            ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/sessions/paper.session.txt.zst)
  set_tests_properties(mcap.run.paper PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  # A failed Monte Carlo episode's failures/episode-k.mcap.
  add_test(NAME mcap.montecarlo.failure
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap/check_mc_failure.sh $<TARGET_FILE:surgauto> ${PROJECT_BINARY_DIR}/mcap-check
            ${CMAKE_CURRENT_BINARY_DIR}/mcap-mc)
  set_tests_properties(mcap.montecarlo.failure PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
  set(_paper ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/sessions/paper)
  add_test(NAME mcap.export.bad_input
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mcap/check_bad_input.sh $<TARGET_FILE:surgauto> ${_paper}.session.txt.zst
            ${_paper}.outputs.txt.zst ${CMAKE_CURRENT_BINARY_DIR}/mcap-bad)
  set_tests_properties(mcap.export.bad_input PROPERTIES TIMEOUT 120)
endif()
# The outputs decoder of `export` and the export of what it decodes (tests/fuzz/fuzz.cmake).
if(TARGET surgauto_session AND TARGET surgauto_mcap)
  include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.cmake)
  find_package(nlohmann_json 3.10 REQUIRED)
  surgauto_add_fuzz(fuzz_outputs SOURCES fuzz/fuzz_outputs.cpp ${PROJECT_SOURCE_DIR}/harness/src/session_mcap.cpp
    ${PROJECT_SOURCE_DIR}/harness/src/mcap_json.cpp ${PROJECT_SOURCE_DIR}/harness/src/world_mcap.cpp
    LIBS surgauto::session surgauto::mcap nlohmann_json::nlohmann_json
    CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/outputs MUTATIONS 3000)
  target_include_directories(fuzz_outputs PRIVATE ${PROJECT_SOURCE_DIR}/harness/src)
endif()
