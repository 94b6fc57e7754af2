# Fuzzing for the whole project (after fmt / cpp-best-practices).
#
#   surgauto_add_fuzz(<name> SOURCES <src>... LIBS <lib>... CORPUS <file-or-dir>...
#                     [MUTATIONS <n>] [SEED <s>] [DICT <file>])
#
# The sources define LLVMFuzzerTestOneInput (and may define LLVMFuzzerInitialize).
# - With -DSURGAUTO_FUZZ=ON and clang: a real libFuzzer target (-fsanitize=fuzzer,address,
#   undefined; with -DSURGAUTO_SANITIZE=ON every library it links is instrumented too, coverage
#   included), registered as the CTest test <name>.fuzz_smoke: scripts/fuzz.sh runs it on its
#   corpus and dictionary for SURGAUTO_FUZZ_SMOKE_SECONDS, failing on any crash, sanitizer report
#   or invariant violation. ./dev fuzz runs every target for longer (FUZZ_SECONDS).
# - Otherwise (any compiler): the same target linked with replay_main.cpp, registered as the CTest
#   test <name>.replay, which runs every corpus input and then MUTATIONS (default 2000)
#   deterministic seeded mutations of them (seed SEED, default 1).
# Each target writes <build>/fuzz/<name>.target (executable, dictionary, corpus) for the scripts;
# the target surgauto_fuzzers builds them all.
include_guard(GLOBAL)

set(SURGAUTO_FUZZ_REPLAY_MAIN ${CMAKE_CURRENT_LIST_DIR}/replay_main.cpp CACHE INTERNAL "replay main of the fuzz targets")
set(SURGAUTO_FUZZ_SMOKE_SECONDS 5 CACHE STRING "Seconds each libFuzzer target runs as the CTest test <name>.fuzz_smoke")
if(NOT TARGET surgauto_fuzzers)
  add_custom_target(surgauto_fuzzers)
endif()

function(surgauto_add_fuzz name)
  cmake_parse_arguments(F "" "MUTATIONS;SEED;DICT" "SOURCES;LIBS;CORPUS" ${ARGN})
  if(NOT F_MUTATIONS)
    set(F_MUTATIONS 2000)
  endif()
  if(NOT F_SEED)
    set(F_SEED 1)
  endif()
  if(SURGAUTO_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(${name} ${F_SOURCES})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
      -fno-omit-frame-pointer)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    add_test(NAME ${name}.fuzz_smoke
             COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh ${PROJECT_BINARY_DIR} ${SURGAUTO_FUZZ_SMOKE_SECONDS} ${name})
    set_tests_properties(${name}.fuzz_smoke PROPERTIES LABELS fuzz_smoke TIMEOUT 600)
  else()
    if(SURGAUTO_FUZZ)
      message(STATUS "surgauto: ${name}: SURGAUTO_FUZZ needs clang; building the replay runner instead")
    endif()
    add_executable(${name} ${F_SOURCES} ${SURGAUTO_FUZZ_REPLAY_MAIN})
    add_test(NAME ${name}.replay COMMAND ${name} --mutations=${F_MUTATIONS} --seed=${F_SEED} ${F_CORPUS})
  endif()
  add_dependencies(surgauto_fuzzers ${name})
  target_link_libraries(${name} PRIVATE ${F_LIBS} $<BUILD_INTERFACE:surgauto_warnings>)
  target_compile_definitions(${name} PRIVATE SURGAUTO_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
  string(REPLACE ";" " " corpus_line "${F_CORPUS}")
  file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/fuzz/${name}.target
    CONTENT "exe=$<TARGET_FILE:${name}>\ndict=${F_DICT}\ncorpus=${corpus_line}\n")
endfunction()
