surgauto_add_bench(bench_motion SOURCES bench/bench_motion.cpp LIBS surgauto::learning)
