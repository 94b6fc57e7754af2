if(TARGET surgauto_robot)
  surgauto_add_bench(bench_robot SOURCES bench/bench_robot.cpp LIBS surgauto::robot)
  # Mesh against capsule queries: the mesh model is written at start-up into the build directory.
  target_sources(bench_robot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/mesh_model.cpp)
  target_include_directories(bench_robot PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_compile_definitions(bench_robot PRIVATE SURGAUTO_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures"
    SURGAUTO_BINARY_DIR="${PROJECT_BINARY_DIR}")
endif()
