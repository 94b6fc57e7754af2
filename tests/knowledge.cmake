# Knowledge-area tests: the rule engine (core), the ontology loader, the Konclude cross-check,
# the exhaustive invariants, and the fuzz targets (replayed under any compiler).
if(TARGET surgauto_knowledge)
  find_package(tinyxml2 REQUIRED)
  surgauto_add_test(test_knowledge_engine SOURCES unit/test_knowledge_engine.cpp LIBS surgauto::knowledge)
  surgauto_add_test(test_knowledge_loader SOURCES unit/test_knowledge_loader.cpp LIBS surgauto::knowledge)
  surgauto_add_test(test_knowledge_exhaustive SOURCES unit/test_knowledge_exhaustive.cpp LIBS surgauto::knowledge)
endif()

# The shipped ontology's rule counts and the paper situations' count, from the files (not from the
# code under test): tests/ontology_counts.cmake.
include(${CMAKE_CURRENT_SOURCE_DIR}/ontology_counts.cmake)
surgauto_ontology_counts(${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/ontology.owx SHIPPED)
surgauto_situation_count(${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/rules/paper_situations.json PAPER_SITUATIONS)
set(SURGAUTO_KNOWLEDGE_COUNTS SURGAUTO_SHIPPED_SWRL_RULES=${SHIPPED_SWRL_RULES} SURGAUTO_SHIPPED_RINGS=${SHIPPED_RINGS}
  SURGAUTO_SHIPPED_GROUND_RULES=${SHIPPED_GROUND_RULES} SURGAUTO_PAPER_SITUATIONS=${PAPER_SITUATIONS})
if(TARGET test_knowledge_engine)
  target_compile_definitions(test_knowledge_engine PRIVATE ${SURGAUTO_KNOWLEDGE_COUNTS})
  target_compile_definitions(test_knowledge_loader PRIVATE ${SURGAUTO_KNOWLEDGE_COUNTS})
endif()
if(TARGET surgauto_knowledge)
  surgauto_add_test(test_knowledge_konclude SOURCES unit/test_knowledge_konclude.cpp
    LIBS surgauto::knowledge tinyxml2::tinyxml2)
endif()

# Fuzz targets (tests/fuzz/fuzz.cmake: libFuzzer with -DSURGAUTO_FUZZ=ON and clang, else replay).
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.cmake)
if(TARGET surgauto_knowledge)
  surgauto_add_fuzz(fuzz_rules SOURCES fuzz/fuzz_rules.cpp LIBS surgauto::knowledge
    CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/rules MUTATIONS 200000)
  surgauto_add_fuzz(fuzz_ontology SOURCES fuzz/fuzz_ontology.cpp LIBS surgauto::knowledge
    CORPUS ${SURGAUTO_FIXTURES_DIR}/fuzz/ontology ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/ontology.owx
    MUTATIONS 20000 DICT ${SURGAUTO_FIXTURES_DIR}/fuzz/ontology.dict)
endif()
if(TARGET surgauto_knowledge AND TARGET surgauto)
  surgauto_add_test(test_knowledge_cli SOURCES unit/test_knowledge_cli.cpp LIBS surgauto::knowledge)
  target_compile_definitions(test_knowledge_cli PRIVATE SURGAUTO_CLI="$<TARGET_FILE:surgauto>" ${SURGAUTO_KNOWLEDGE_COUNTS})
  add_dependencies(test_knowledge_cli surgauto)
endif()
if(TARGET surgauto_knowledge)
  surgauto_add_fuzz(fuzz_situations SOURCES fuzz/fuzz_situations.cpp LIBS surgauto::knowledge
    CORPUS ${SURGAUTO_FIXTURES_DIR}/tasks/peg_and_ring/rules/paper_situations.json ${SURGAUTO_FIXTURES_DIR}/fuzz/situations
    MUTATIONS 20000 DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/dict/situations.dict)
endif()
if(TARGET surgauto_knowledge)
  # The clingo cross-check (Debian package gringo; skips with a message when clingo is missing).
  surgauto_add_test(test_knowledge_asp SOURCES unit/test_knowledge_asp.cpp LIBS surgauto::knowledge)
endif()
if(TARGET surgauto_config)
  # Tasks are data: every task folder configures a controller; the generic sources name no task.
  surgauto_add_test(test_task_folders SOURCES unit/test_task_folders.cpp LIBS surgauto::config)
endif()
