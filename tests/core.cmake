# Core-level tests that need no camera or robot adapter: the controller's parts and their
# contract (phases, holds, limits, time base), settings as text, pose conversions, and the tick
# path's undefined symbols.
surgauto_add_test(test_pose SOURCES unit/test_pose.cpp LIBS surgauto::core)
surgauto_add_test(test_safety_filter SOURCES unit/test_safety_filter.cpp LIBS surgauto::core)
surgauto_add_test(test_settings SOURCES unit/test_settings.cpp LIBS surgauto::io)
if(TARGET surgauto_config AND TARGET surgauto_session)
  surgauto_add_test(test_controller SOURCES unit/test_controller.cpp LIBS surgauto::config surgauto::session)
  surgauto_add_test(test_session SOURCES unit/test_session.cpp LIBS surgauto::config surgauto::session)
endif()
find_program(SURGAUTO_NM NAMES nm)
if(SURGAUTO_NM AND NOT SURGAUTO_SANITIZED)
  add_test(NAME core.symbols COMMAND ${CMAKE_COMMAND} -DNM=${SURGAUTO_NM} -DLIB=$<TARGET_FILE:surgauto_core>
           -P ${CMAKE_CURRENT_SOURCE_DIR}/core_symbols.cmake)
endif()
