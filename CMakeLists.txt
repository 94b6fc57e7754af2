cmake_minimum_required(VERSION 3.22)
project(surgauto VERSION 0.1.0 LANGUAGES C CXX)

# ---------------------------------------------------------------------------------------------
# Options. core/ needs only Eigen and SUNDIALS; everything else can be switched off.
option(SURGAUTO_BUILD_ADAPTERS "Build adapters/ (I/O, knowledge, robot, camera)" ON)
option(SURGAUTO_BUILD_HARNESS "Build the surgauto command-line program" ON)
# Tests, benchmarks and install rules only when surgauto is the top-level project (not when a
# parent project adds it with add_subdirectory or FetchContent), unless asked for.
option(SURGAUTO_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(SURGAUTO_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(SURGAUTO_INSTALL "Generate install and export rules" ${PROJECT_IS_TOP_LEVEL})
option(SURGAUTO_WITH_KNOWLEDGE "Build the ontology (OWL/SWRL) adapter" ON)
option(SURGAUTO_WITH_ROBOT "Build the robot adapter (urdfdom, FCL)" ON)
option(SURGAUTO_WITH_CAMERA "Build the camera adapter (PCL, OpenCV)" ON)
# The physics world (adapters/sim) needs MuJoCo (Debian libmujoco-dev 2.2.2): on when it is found.
find_package(mujoco 2.2 CONFIG QUIET)
option(SURGAUTO_WITH_SIM "Build the physics world adapter (MuJoCo)" ${mujoco_FOUND})
option(SURGAUTO_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(SURGAUTO_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SURGAUTO_TSAN "Build with ThreadSanitizer" OFF)
option(SURGAUTO_WERROR "Treat warnings in surgauto's own code as errors (the clang build of ./dev test)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

include(GNUInstallDirs)
include(cmake/SurgautoFloatingPoint.cmake)

include(cmake/SurgautoSanitizers.cmake)

# ---------------------------------------------------------------------------------------------
# Dependencies of core: Eigen and SUNDIALS (ARKODE + serial N_Vector) only.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED CONFIG)

add_subdirectory(core)

if(SURGAUTO_BUILD_ADAPTERS)
  add_subdirectory(adapters)
endif()
if(SURGAUTO_BUILD_ADAPTERS AND SURGAUTO_BUILD_HARNESS)
  add_subdirectory(harness)
endif()

if(SURGAUTO_BUILD_TESTS OR SURGAUTO_BUILD_BENCHMARKS OR SURGAUTO_FUZZ)
  enable_testing()
  add_subdirectory(tests)
endif()
surgauto_link_sanitizer_defaults(${PROJECT_SOURCE_DIR})

# ---------------------------------------------------------------------------------------------
# Install and export: find_package(surgauto [COMPONENTS ...]) from another project.
if(SURGAUTO_INSTALL)
include(CMakePackageConfigHelpers)
set(SURGAUTO_INSTALL_FIXTURES_DIR ${CMAKE_INSTALL_DATADIR}/surgauto/fixtures)
configure_package_config_file(cmake/surgautoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/surgautoConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surgauto
  PATH_VARS SURGAUTO_INSTALL_FIXTURES_DIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/surgautoConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(EXPORT surgautoTargets NAMESPACE surgauto:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surgauto)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/surgautoConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/surgautoConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/surgauto)
# The fixtures a consumer needs to configure a Controller from files (each task folder: ontology, DMPs, boards,
# scenarios, robot model and the recorded sessions with their golden outputs).
install(DIRECTORY fixtures/tasks fixtures/robots
        DESTINATION ${CMAKE_INSTALL_DATADIR}/surgauto/fixtures)
endif()
