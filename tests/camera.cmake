# Camera adapter tests: simulated camera, frame files, perception, tracking, CLI.
if(TARGET surgauto_camera)
  surgauto_add_test(test_camera_perceive SOURCES unit/test_camera_perceive.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_hard_cases SOURCES unit/test_camera_hard_cases.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_track SOURCES unit/test_camera_track.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_render SOURCES unit/test_camera_render.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_annotate SOURCES unit/test_camera_annotate.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_frame_io SOURCES unit/test_camera_frame_io.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_ring_model SOURCES unit/test_camera_ring_model.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_stage SOURCES unit/test_camera_stage.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_sector SOURCES unit/test_camera_sector.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_border SOURCES unit/test_camera_border.cpp LIBS surgauto::camera)
  surgauto_add_test(test_peg_slots SOURCES unit/test_peg_slots.cpp LIBS surgauto::camera surgauto::config)
endif()

# The CLI: render a frame, perceive it (JSON + picture), and the documented exit codes on bad input.
if(TARGET surgauto_camera AND TARGET surgauto)
  set(_cam_out ${PROJECT_BINARY_DIR}/camera-cli)
  add_test(NAME camera.cli.render COMMAND surgauto render --scene ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/scenes/paper.yaml
           --out ${_cam_out}/paper --seed 3 --time-ns 250000000)
  add_test(NAME camera.cli.perceive COMMAND surgauto perceive --frame ${_cam_out}/paper
           --out ${_cam_out}/paper.json --picture ${_cam_out}/paper.png)
  set_tests_properties(camera.cli.perceive PROPERTIES DEPENDS camera.cli.render
    PASS_REGULAR_EXPRESSION "ring red .*ring green .*ring blue .*peg  red .*missing: nothing")
  add_test(NAME camera.cli.track COMMAND sh -c "\"$0\" render --scene \"$1\" --out \"$2\" --gripper 0.5,0.0,0.15 --hold red && \"$0\" perceive --frame \"$2\" --track red --tcp 0.5,0.0,0.15 --gripper 0.5,0.0,0.15 --opening 0.012"
           $<TARGET_FILE:surgauto> ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/scenes/paper.yaml ${_cam_out}/held)
  set_tests_properties(camera.cli.track PROPERTIES PASS_REGULAR_EXPRESSION "tracking red: valid")
  # Exit code 3 (bad input) with one line naming the file.
  add_test(NAME camera.cli.missing_frame COMMAND sh -c "\"$0\" perceive --frame /nonexistent/frame 2>&1; test $? -eq 3"
           $<TARGET_FILE:surgauto>)
  set_tests_properties(camera.cli.missing_frame PROPERTIES PASS_REGULAR_EXPRESSION "surgauto perceive: error: /nonexistent/frame: not a frame directory")
  add_test(NAME camera.cli.truncated_pcd COMMAND sh -c "mkdir -p \"$1\" && cp \"$2\"/camera.json \"$2\"/colour.png \"$1\"/ && head -c 1000 \"$2\"/cloud.pcd > \"$1\"/cloud.pcd && \"$0\" perceive --frame \"$1\" 2>&1; test $? -eq 3"
           $<TARGET_FILE:surgauto> ${_cam_out}/truncated ${_cam_out}/paper)
  set_tests_properties(camera.cli.truncated_pcd PROPERTIES DEPENDS camera.cli.render
    PASS_REGULAR_EXPRESSION "cloud.pcd: truncated binary PCD")
  add_test(NAME camera.cli.bad_colour COMMAND sh -c "\"$0\" perceive --frame \"$1\" --track mauve --tcp 0,0,0 2>&1; test $? -eq 2"
           $<TARGET_FILE:surgauto> ${_cam_out}/paper)
  set_tests_properties(camera.cli.bad_colour PROPERTIES DEPENDS camera.cli.render PASS_REGULAR_EXPRESSION "usage error: --track: 'mauve'")
endif()

# Fuzz targets of the frame decoders (tests/fuzz/fuzz.cmake: libFuzzer with -DSURGAUTO_FUZZ=ON and
# clang, else a replay CTest <name>.replay).
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.cmake)
if(TARGET surgauto_camera)
  surgauto_add_fuzz(fuzz_pcd SOURCES fuzz/fuzz_pcd.cpp LIBS surgauto::camera
    CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/pcd MUTATIONS 20000 DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/dict/pcd.dict)
  surgauto_add_fuzz(fuzz_png SOURCES fuzz/fuzz_png.cpp LIBS surgauto::camera
    CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/png MUTATIONS 20000 DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/dict/png.dict)
  surgauto_add_fuzz(fuzz_camera_json SOURCES fuzz/fuzz_camera_json.cpp LIBS surgauto::camera
    CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/camera_json MUTATIONS 20000 DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/dict/camera_json.dict)
endif()
