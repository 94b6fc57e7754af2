# The surgauto command-line program. Each adapter area adds its subcommands here when enabled.
find_package(CLI11 2.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(surgauto_harness_lib STATIC
  src/cli_common.cpp
  src/demo_generator.cpp
  src/plot.cpp
  src/cmd_motion.cpp
)
target_include_directories(surgauto_harness_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(surgauto_harness_lib PUBLIC surgauto::core surgauto::learning surgauto::io CLI11::CLI11
  opencv_core opencv_imgproc opencv_imgcodecs PRIVATE surgauto_warnings)

add_executable(surgauto src/main.cpp)
target_link_libraries(surgauto PRIVATE surgauto_harness_lib surgauto_warnings)

# Optional areas: each brings its own cmd_<area>.cpp and a SURGAUTO_HAVE_<AREA> definition.
if(TARGET surgauto_knowledge)
  target_sources(surgauto_harness_lib PRIVATE src/cmd_rules.cpp)
  target_link_libraries(surgauto_harness_lib PUBLIC surgauto::knowledge)
  target_compile_definitions(surgauto_harness_lib PUBLIC SURGAUTO_HAVE_KNOWLEDGE=1)
endif()
if(TARGET surgauto_robot)
  target_sources(surgauto_harness_lib PRIVATE src/cmd_robot.cpp src/robot_options.cpp)
  target_link_libraries(surgauto_harness_lib PUBLIC surgauto::robot)
  target_compile_definitions(surgauto_harness_lib PUBLIC SURGAUTO_HAVE_ROBOT=1)
endif()
if(TARGET surgauto_camera)
  target_sources(surgauto_harness_lib PRIVATE src/cmd_camera.cpp)
  target_link_libraries(surgauto_harness_lib PUBLIC surgauto::camera)
  target_compile_definitions(surgauto_harness_lib PUBLIC SURGAUTO_HAVE_CAMERA=1)
endif()


if(SURGAUTO_INSTALL)
  install(TARGETS surgauto RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# The closed loop needs the knowledge, robot and camera adapters and the physics world (MuJoCo).
if(TARGET surgauto_knowledge AND TARGET surgauto_robot AND TARGET surgauto_camera AND TARGET surgauto_sim)
  find_package(yaml-cpp REQUIRED)
  find_package(nlohmann_json 3.10 REQUIRED)
  target_sources(surgauto_harness_lib PRIVATE src/scenario.cpp src/simulation.cpp src/sim_loop.cpp src/camera_feed.cpp src/fault_injector.cpp src/run_record.cpp
    src/run_verdict.cpp src/stop_reason.cpp src/ring_lookup.cpp src/plant_setup.cpp src/distribution.cpp src/montecarlo.cpp src/report.cpp src/cmd_loop.cpp)
  find_package(Threads REQUIRED)
  target_link_libraries(surgauto_harness_lib PUBLIC Threads::Threads)
  target_link_libraries(surgauto_harness_lib PUBLIC surgauto::session surgauto::config surgauto::sim yaml-cpp nlohmann_json::nlohmann_json)
  target_compile_definitions(surgauto_harness_lib PUBLIC SURGAUTO_HAVE_LOOP=1)
  add_subdirectory(examples)
endif()

# export: a recorded session as an MCAP file (needs the session and MCAP adapters).
if(TARGET surgauto_session AND TARGET surgauto_mcap)
  find_package(nlohmann_json 3.10 REQUIRED)
  target_sources(surgauto_harness_lib PRIVATE src/cmd_export.cpp src/session_mcap.cpp src/mcap_json.cpp src/world_mcap.cpp)
  target_link_libraries(surgauto_harness_lib PUBLIC surgauto::session surgauto::mcap nlohmann_json::nlohmann_json)
  target_compile_definitions(surgauto_harness_lib PUBLIC SURGAUTO_HAVE_EXPORT=1)
endif()
