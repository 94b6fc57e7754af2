# Knowledge-area tests: the rule engine (core), the ontology loader, the Konclude cross-check,
# the exhaustive invariants, and the fuzz targets (replayed under any compiler).
if(TARGET surgauto_knowledge)
  find_package(tinyxml2 REQUIRED)
  surgauto_add_test(test_knowledge_engine SOURCES unit/test_knowledge_engine.cpp LIBS surgauto::knowledge)
  surgauto_add_test(test_knowledge_loader SOURCES unit/test_knowledge_loader.cpp LIBS surgauto::knowledge)
  surgauto_add_test(test_knowledge_exhaustive SOURCES unit/test_knowledge_exhaustive.cpp LIBS surgauto::knowledge)
endif()
if(TARGET surgauto_knowledge)
  surgauto_add_test(test_knowledge_konclude SOURCES unit/test_knowledge_konclude.cpp
    LIBS surgauto::knowledge tinyxml2::tinyxml2)
endif()
