if(TARGET surgauto_robot)
  surgauto_add_bench(bench_robot SOURCES bench/bench_robot.cpp LIBS surgauto::robot)
endif()
