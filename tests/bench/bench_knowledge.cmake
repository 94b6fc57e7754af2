# Knowledge benchmarks: load + ground + compile of the shipped ontology, one tick of the engine.
if(TARGET surgauto_knowledge)
  surgauto_add_bench(bench_knowledge SOURCES ${CMAKE_CURRENT_LIST_DIR}/bench_knowledge.cpp LIBS surgauto::knowledge)
endif()
