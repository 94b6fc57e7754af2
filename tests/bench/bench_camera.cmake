# Camera benchmarks: render, perceive, track (Google Benchmark).
if(TARGET surgauto_camera)
  surgauto_add_bench(bench_camera SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_camera.cpp LIBS surgauto::camera)
endif()
