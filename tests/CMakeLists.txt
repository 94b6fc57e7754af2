# GoogleTest unit/integration/golden tests, fuzz targets and benchmarks, all registered with CTest.
include(GoogleTest)
find_package(GTest REQUIRED)

# Test support: the scoped heap-allocation guard (replaces malloc/free for the test binary).
add_library(surgauto_test_support OBJECT support/alloc_guard.cpp)
target_include_directories(surgauto_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support)
if(SURGAUTO_SANITIZED)
  target_compile_definitions(surgauto_test_support PUBLIC SURGAUTO_SANITIZED=1)
endif()

set(SURGAUTO_FIXTURES_DIR ${PROJECT_SOURCE_DIR}/fixtures)

# surgauto_add_test(NAME src... LIBS lib...): one gtest executable, each TEST a CTest test.
function(surgauto_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES} $<TARGET_OBJECTS:surgauto_test_support>)
  target_link_libraries(${name} PRIVATE ${T_LIBS} surgauto_test_support GTest::gtest GTest::gtest_main surgauto_warnings)
  target_compile_definitions(${name} PRIVATE SURGAUTO_FIXTURES_DIR="${SURGAUTO_FIXTURES_DIR}"
    SURGAUTO_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SURGAUTO_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

if(SURGAUTO_BUILD_TESTS)
  # The allocation guard counts what it claims to (skipped under sanitizers, where it is off).
  find_package(Threads REQUIRED)
  surgauto_add_test(test_alloc_guard SOURCES unit/test_alloc_guard.cpp LIBS Threads::Threads)
  include(${CMAKE_CURRENT_SOURCE_DIR}/motion.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/core.cmake)
  foreach(area knowledge robot camera sim mcap)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
      include(${CMAKE_CURRENT_SOURCE_DIR}/${area}.cmake)
    endif()
  endforeach()
  include(${CMAKE_CURRENT_SOURCE_DIR}/golden/golden.cmake)
  # ./dev's build directories from an absolute or a relative BUILD_DIR (./dev paths builds nothing).
  add_test(NAME dev.paths COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dev_paths.sh ${PROJECT_SOURCE_DIR})
  set_tests_properties(dev.paths PROPERTIES TIMEOUT 30)
  # ./dev's ASan exclusion is an expression CTest reads, and excludes what it names.
  add_test(NAME dev.asan_exclude COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dev_asan_exclude.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(dev.asan_exclude PROPERTIES TIMEOUT 60)
  include(${CMAKE_CURRENT_SOURCE_DIR}/golden/determinism.cmake)
endif()

if(SURGAUTO_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  function(surgauto_add_bench name)
    cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${B_SOURCES})
    target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main surgauto_warnings)
    target_compile_definitions(${name} PRIVATE SURGAUTO_FIXTURES_DIR="${SURGAUTO_FIXTURES_DIR}")
    # Smoke run in CTest (one short repetition) so a benchmark cannot rot; figures come from ./dev bench.
    add_test(NAME ${name}.smoke COMMAND ${name} --benchmark_min_time=0.001)
  endfunction()
  foreach(area motion knowledge robot camera loop sim)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_${area}.cmake)
      include(${CMAKE_CURRENT_SOURCE_DIR}/bench/bench_${area}.cmake)
    endif()
  endforeach()
endif()
