# Camera adapter tests: simulated camera, frame files, perception, tracking, CLI.
if(TARGET surgauto_camera)
  surgauto_add_test(test_camera_perceive SOURCES unit/test_camera_perceive.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_hard_cases SOURCES unit/test_camera_hard_cases.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_track SOURCES unit/test_camera_track.cpp LIBS surgauto::camera)
  surgauto_add_test(test_camera_render SOURCES unit/test_camera_render.cpp LIBS surgauto::camera)
endif()
