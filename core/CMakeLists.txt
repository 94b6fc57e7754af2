# surgauto::core: pure, allocation-free per tick, deterministic. Eigen + SUNDIALS + std only.
add_library(surgauto_core
  src/status.cpp
  src/rules_facts.cpp
  src/rules_engine.cpp
  src/forcing_term.cpp
  src/superquadric.cpp
  src/obstacle_field.cpp
  src/dmp_model.cpp
  src/dmp_learning.cpp
  src/dmp_rollout.cpp
  src/controller.cpp
)
add_library(surgauto::core ALIAS surgauto_core)
set_target_properties(surgauto_core PROPERTIES EXPORT_NAME core OUTPUT_NAME surgauto_core)
target_include_directories(surgauto_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(surgauto_core
  PUBLIC surgauto::fp_rules Eigen3::Eigen
  PRIVATE SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared $<BUILD_INTERFACE:surgauto_warnings>)
# core never throws: build it without exceptions so that a throw cannot creep in.
target_compile_options(surgauto_core PRIVATE -fno-exceptions)

install(TARGETS surgauto_core EXPORT surgautoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
