# Knowledge-area tests: the rule engine (core), the ontology loader, the Konclude cross-check,
# the exhaustive invariants, and the fuzz targets (replayed under any compiler).
if(TARGET surgauto_knowledge)
  surgauto_add_test(test_knowledge_engine SOURCES unit/test_knowledge_engine.cpp LIBS surgauto::knowledge)
endif()
