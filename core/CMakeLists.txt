# surgauto::core: pure, allocation-free per tick, deterministic. Eigen + SUNDIALS + std only.
# Exactly what runs in a control tick, plus its set-up (files named *_setup.cpp: the only ones
# allowed to allocate; tests/core_symbols.cmake checks the objects' undefined symbols).
add_library(surgauto_core
  src/status.cpp
  src/pose.cpp
  src/task_facts.cpp
  src/rule_table.cpp
  src/rule_engine.cpp
  src/forcing_term.cpp
  src/superquadric.cpp
  src/obstacle_field.cpp
  src/dmp_model.cpp
  src/dmp_rollout.cpp
  src/dmp_rollout_setup.cpp
  src/world_model.cpp
  src/motion_plan.cpp
  src/grasp_target.cpp
  src/settle_judge.cpp
  src/action_executor.cpp
  src/safety_filter.cpp
  src/controller.cpp
  src/controller_setup.cpp
)
add_library(surgauto::core ALIAS surgauto_core)
set_target_properties(surgauto_core PROPERTIES EXPORT_NAME core OUTPUT_NAME surgauto_core)
target_include_directories(surgauto_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# fp_rules is PUBLIC because core's headers hold inline arithmetic that must give the same bits in
# a consumer's translation units as in ours: DmpModel::forcing (a matrix-vector product),
# DmpParams::damping, the Eigen fixed-size expressions of Pose, Percept and RobotState that a
# consumer instantiates. Nothing else is pushed onto consumers.
target_link_libraries(surgauto_core
  PUBLIC surgauto::fp_rules Eigen3::Eigen
  PRIVATE SUNDIALS::arkode_shared SUNDIALS::nvecserial_shared $<BUILD_INTERFACE:surgauto_warnings>)
# core never throws: build it without exceptions so that a throw cannot creep in.
target_compile_options(surgauto_core PRIVATE -fno-exceptions)
# In the fuzz build the core keeps its edge coverage (what guides the fuzzer through the tick) but
# not libFuzzer's comparison tracing: at -O1 Eigen's fixed-size loops are not unrolled, and the
# hook on every loop counter's compare was half of fuzz_controller's time (44 inputs a second).
# The comparisons the fuzzer has to solve are the target's own byte decoding, which keeps it.
if(SURGAUTO_SANITIZE AND SURGAUTO_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  target_compile_options(surgauto_core PRIVATE -fno-sanitize-coverage=trace-cmp)
endif()

# surgauto::learning: learning DMPs from demonstrations (offline; allocates: Eigen dynamic
# matrices). Apart from the tick path so that surgauto::core is exactly what runs per tick.
add_library(surgauto_learning src/dmp_learning.cpp)
add_library(surgauto::learning ALIAS surgauto_learning)
set_target_properties(surgauto_learning PROPERTIES EXPORT_NAME learning OUTPUT_NAME surgauto_learning)
target_link_libraries(surgauto_learning PUBLIC surgauto::core PRIVATE $<BUILD_INTERFACE:surgauto_warnings>)
target_compile_options(surgauto_learning PRIVATE -fno-exceptions)

if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_core surgauto_learning EXPORT surgautoTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
