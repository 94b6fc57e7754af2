# The core's tick over a whole recorded session, and in a steady DMP phase (docs/examples.md).
if(TARGET surgauto_knowledge AND TARGET surgauto_robot AND TARGET surgauto_camera)
  surgauto_add_bench(bench_loop SOURCES bench/bench_loop.cpp LIBS surgauto_harness_lib)
endif()
# The smoke replays the golden 1 kHz session only: the other rates record the task closed loop in
# the physics world first (about 30 s of the suite's time); ./dev bench runs them all.
if(TEST bench_loop.smoke)
  set_tests_properties(bench_loop.smoke PROPERTIES ENVIRONMENT "BENCHMARK_FILTER=BM_SessionTick/hz:1000|BM_DmpPhaseTick|BM_SafeStopProfile")
endif()
