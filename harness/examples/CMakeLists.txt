# "Linking into a real controller": the core inside a libfranka-shaped 1 kHz callback and behind a
# ros2_control-shaped update(time, period), fed by the simulated arm, IK and camera
# (docs/examples.md). Neither libfranka nor ROS is needed: their types are plain stand-ins.
find_package(Threads REQUIRED)

# The examples' shared set-up (example_task.hpp): the harness's loaders, the one simulated plant.
add_library(surgauto_examples_sim INTERFACE)
target_include_directories(surgauto_examples_sim INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(surgauto_examples_sim INTERFACE surgauto_harness_lib)

foreach(example libfranka_shaped ros2_control_shaped)
  string(REPLACE "_shaped" "" short ${example})
  add_executable(surgauto_example_${short} ${example}.cpp)
  target_link_libraries(surgauto_example_${short} PRIVATE surgauto_examples_sim Threads::Threads surgauto_warnings)
  target_compile_definitions(surgauto_example_${short} PRIVATE SURGAUTO_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
endforeach()

if(SURGAUTO_BUILD_TESTS)
  # Smoke runs (a few simulated seconds each, exit 0: no safe stop, no abort), and the loop's
  # rejection of a non-finite command (exit 2, and it says so). harness/ has no CTest directory of
  # its own, so the tests are handed to the top-level CTestTestfile through TEST_INCLUDE_FILES.
  set(_lf $<TARGET_FILE:surgauto_example_libfranka>)
  set(_ros $<TARGET_FILE:surgauto_example_ros2_control>)
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/examples_tests.cmake CONTENT
"add_test(examples.libfranka_shaped.smoke \"${_lf}\" --seconds 3)
add_test(examples.ros2_control_shaped.smoke \"${_ros}\" --seconds 3)
# The whole paper task through update(): deterministic (simulated time), about 6 s of wall time.
add_test(examples.ros2_control_shaped.paper_task \"${_ros}\")
add_test(examples.libfranka_shaped.rejects_nan \"${_lf}\" --seconds 1 --inject-nan-at 200)
set_tests_properties(examples.libfranka_shaped.rejects_nan PROPERTIES PASS_REGULAR_EXPRESSION \"aborted: non-finite command at tick 200\")
# Wall-clock loops: on a machine that holds the control thread longer than a tick may give
# (limits.max_period_ns, 20 ms), the core refuses that tick; the example says so and exits 4, and
# the run is skipped, not passed (it measured nothing about the core).
set_tests_properties(examples.libfranka_shaped.smoke PROPERTIES SKIP_RETURN_CODE 4)
set_tests_properties(examples.libfranka_shaped.rejects_nan PROPERTIES SKIP_REGULAR_EXPRESSION \"no 1 kHz timing here\")
set_tests_properties(examples.libfranka_shaped.smoke examples.ros2_control_shaped.smoke examples.ros2_control_shaped.paper_task examples.libfranka_shaped.rejects_nan PROPERTIES TIMEOUT 120 LABELS examples)
")
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/examples_tests.cmake)
endif()

# Unit tests of the pasted pieces (the triple buffer, CoreCallback over the recorded paper session).
if(SURGAUTO_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_executable(test_examples ${PROJECT_SOURCE_DIR}/tests/unit/test_examples.cpp ${PROJECT_SOURCE_DIR}/tests/support/alloc_guard.cpp)
  target_include_directories(test_examples PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_link_libraries(test_examples PRIVATE surgauto_examples_sim Threads::Threads GTest::gtest GTest::gtest_main surgauto_warnings)
  target_compile_definitions(test_examples PRIVATE SURGAUTO_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
  if(SURGAUTO_SANITIZED)
    target_compile_definitions(test_examples PRIVATE SURGAUTO_SANITIZED=1)
  endif()
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/examples_unit_tests.cmake CONTENT
"add_test(examples.unit \"$<TARGET_FILE:test_examples>\")
set_tests_properties(examples.unit PROPERTIES TIMEOUT 120 LABELS examples)
")
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_BINARY_DIR}/examples_unit_tests.cmake)
endif()
