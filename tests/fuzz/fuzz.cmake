# Fuzzing for the whole project (after fmt / cpp-best-practices).
#
#   surgauto_add_fuzz(<name> SOURCES <src>... LIBS <lib>... CORPUS <file-or-dir>...
#                     [MUTATIONS <n>] [SEED <s>] [DICT <file>])
#
# The sources define LLVMFuzzerTestOneInput (and may define LLVMFuzzerInitialize).
# - With -DSURGAUTO_FUZZ=ON and clang: a real libFuzzer target (-fsanitize=fuzzer,address,
#   undefined). scripts/fuzz.sh
#   runs the fuzzers for a given time (./dev fuzz; scripts/fuzz-smoke.sh for the short run).
# - Otherwise (any compiler): the same target linked with replay_main.cpp, registered as the CTest
#   test <name>.replay, which runs every corpus input and then MUTATIONS (default 2000)
#   deterministic seeded mutations of them (seed SEED, default 1).
# Each target writes <build>/fuzz/<name>.target (executable, dictionary, corpus) for the scripts.
include_guard(GLOBAL)

set(SURGAUTO_FUZZ_REPLAY_MAIN ${CMAKE_CURRENT_LIST_DIR}/replay_main.cpp CACHE INTERNAL "replay main of the fuzz targets")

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
  else()
    if(SURGAUTO_FUZZ)
      message(STATUS "surgauto: ${name}: SURGAUTO_FUZZ needs clang; building the replay runner instead")
    endif()
    add_executable(${name} ${F_SOURCES} ${SURGAUTO_FUZZ_REPLAY_MAIN})
    add_test(NAME ${name}.replay COMMAND ${name} --mutations=${F_MUTATIONS} --seed=${F_SEED} ${F_CORPUS})
  endif()
  target_link_libraries(${name} PRIVATE ${F_LIBS} $<BUILD_INTERFACE:surgauto_warnings>)
  target_compile_definitions(${name} PRIVATE SURGAUTO_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
  string(REPLACE ";" " " corpus_line "${F_CORPUS}")
  file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/fuzz/${name}.target
    CONTENT "exe=$<TARGET_FILE:${name}>\ndict=${F_DICT}\ncorpus=${corpus_line}\n")
endfunction()
