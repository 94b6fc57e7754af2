# Motion-layer tests (core DMP, potentials, io, motion CLI).
surgauto_add_test(test_fp_tripwire SOURCES unit/test_fp_tripwire.cpp LIBS surgauto::core)
surgauto_add_test(test_dmp SOURCES unit/test_dmp.cpp LIBS surgauto::learning)
surgauto_add_test(test_dmp_orientation SOURCES unit/test_dmp_orientation.cpp LIBS surgauto::learning)
surgauto_add_test(test_potentials SOURCES unit/test_potentials.cpp LIBS surgauto::core)
surgauto_add_test(test_io SOURCES unit/test_io.cpp LIBS surgauto::io surgauto::learning)
# The one reader of input files: regular files only, of bounded size (adapters/io/read_file.hpp).
surgauto_add_test(test_read_file SOURCES unit/test_read_file.cpp LIBS surgauto::io)
surgauto_add_test(test_motion_fixtures SOURCES unit/test_motion_fixtures.cpp LIBS surgauto_harness_lib)
surgauto_add_test(test_cli_motion SOURCES unit/test_cli_motion.cpp LIBS surgauto::core)
target_compile_definitions(test_cli_motion PRIVATE SURGAUTO_EXE="$<TARGET_FILE:surgauto>")
add_dependencies(test_cli_motion surgauto)
# find_package(surgauto) from another project, against the installed tree.
# The consumer is built with the same compilers (and, in a sanitized build, links the sanitizer runtimes
# the installed libraries need).
set(_consumer_link "")
if(SURGAUTO_SANITIZE)
  set(_consumer_link "-fsanitize=address,undefined")
elseif(SURGAUTO_TSAN)
  set(_consumer_link "-fsanitize=thread")
endif()
add_test(NAME install.consumer COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
         "-DC_COMPILER=${CMAKE_C_COMPILER}" "-DCXX_COMPILER=${CMAKE_CXX_COMPILER}" "-DLINK_FLAGS=${_consumer_link}"
         -DWORK_DIR=${PROJECT_BINARY_DIR}/consumer-test -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install.consumer PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
