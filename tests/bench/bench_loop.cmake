# The core's tick over a whole recorded session, and in a steady DMP phase (docs/examples.md).
if(TARGET surgauto_knowledge AND TARGET surgauto_robot AND TARGET surgauto_camera)
  surgauto_add_bench(bench_loop SOURCES bench/bench_loop.cpp LIBS surgauto_harness_lib)
endif()
