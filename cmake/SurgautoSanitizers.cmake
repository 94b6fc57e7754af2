# Sanitizer builds.
#   SURGAUTO_SANITIZE=ON  AddressSanitizer + UndefinedBehaviorSanitizer (LeakSanitizer included) on
#                         every object; with SURGAUTO_FUZZ and clang also libFuzzer coverage
#                         (-fsanitize=fuzzer-no-link; the fuzz targets link -fsanitize=fuzzer).
#   SURGAUTO_TSAN=ON      ThreadSanitizer on every object (./dev test builds only the threaded
#                         examples and their tests that way).
# Every executable gets tests/sanitizers/sanitizer_defaults.cpp.in: default options and the
# checked-in suppressions (lsan.supp, tsan.supp), so every run uses them however it is started
# (CTest, gtest discovery at build time, the fuzz scripts, by hand).
if(SURGAUTO_SANITIZE AND SURGAUTO_TSAN)
  message(FATAL_ERROR "SURGAUTO_SANITIZE and SURGAUTO_TSAN cannot be combined (separate build directories)")
endif()
if(SURGAUTO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  if(SURGAUTO_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
  add_link_options(-fsanitize=address,undefined)
elseif(SURGAUTO_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

if(SURGAUTO_SANITIZE OR SURGAUTO_TSAN)
  set(SURGAUTO_SANITIZED ON)
  set(_dir ${PROJECT_SOURCE_DIR}/tests/sanitizers)
  file(READ ${_dir}/lsan.supp SURGAUTO_LSAN_SUPPRESSIONS)
  file(READ ${_dir}/tsan.supp SURGAUTO_TSAN_SUPPRESSIONS)
  set_property(DIRECTORY ${PROJECT_SOURCE_DIR} APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_dir}/lsan.supp ${_dir}/tsan.supp)
  set(SURGAUTO_ASAN_DEFAULTS "detect_leaks=1:check_initialization_order=1:strict_init_order=1")
  set(SURGAUTO_UBSAN_DEFAULTS "print_stacktrace=1:halt_on_error=1")
  set(SURGAUTO_TSAN_DEFAULTS "halt_on_error=1:second_deadlock_stack=1")
  configure_file(${_dir}/sanitizer_defaults.cpp.in ${PROJECT_BINARY_DIR}/sanitizer_defaults.cpp @ONLY)
  add_library(surgauto_sanitizer_defaults OBJECT ${PROJECT_BINARY_DIR}/sanitizer_defaults.cpp)
else()
  set(SURGAUTO_SANITIZED OFF)
endif()

# Called at the end of the top-level CMakeLists: links the defaults into every executable.
function(surgauto_link_sanitizer_defaults dir)
  if(NOT TARGET surgauto_sanitizer_defaults)
    return()
  endif()
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  foreach(t ${targets})
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "EXECUTABLE")
      target_link_libraries(${t} PRIVATE surgauto_sanitizer_defaults)
    endif()
  endforeach()
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(d ${subdirs})
    surgauto_link_sanitizer_defaults(${d})
  endforeach()
endfunction()
