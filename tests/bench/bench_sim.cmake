if(TARGET surgauto_sim)
  surgauto_add_bench(bench_sim SOURCES bench/bench_sim.cpp LIBS surgauto::sim)
endif()
