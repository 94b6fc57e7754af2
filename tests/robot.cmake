# Robot adapter tests: URDF loading, kinematics against the DH table, FCL collisions, the
# certified segment check, IK, the joint-space planner, the simulated arm, the ik/fk command line.
if(TARGET surgauto_robot)
  surgauto_add_test(test_robot_model SOURCES unit/test_robot_model.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_kinematics SOURCES unit/test_robot_kinematics.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_collision SOURCES unit/test_robot_collision.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_segment SOURCES unit/test_robot_segment.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_ik SOURCES unit/test_robot_ik.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_planner SOURCES unit/test_robot_planner.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_joint_reference SOURCES unit/test_robot_joint_reference.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_grasp_check SOURCES unit/test_robot_grasp_check.cpp LIBS surgauto::robot surgauto::scene)
  if(TARGET surgauto)
    surgauto_add_test(test_robot_cli SOURCES unit/test_robot_cli.cpp LIBS surgauto::robot)
    target_compile_definitions(test_robot_cli PRIVATE SURGAUTO_EXE="$<TARGET_FILE:surgauto>")
    add_dependencies(test_robot_cli surgauto)
  endif()
endif()

# Robot descriptions under other link names: exemptions from the tree, derived skip lists.
if(TARGET surgauto_robot AND TARGET surgauto)
  surgauto_add_test(test_robot_description SOURCES unit/test_robot_description.cpp support/mesh_model.cpp LIBS surgauto::robot surgauto::scene)
  target_compile_definitions(test_robot_description PRIVATE SURGAUTO_EXE="$<TARGET_FILE:surgauto>")
  add_dependencies(test_robot_description surgauto)
endif()

# Collision meshes and tool links (issue 12): a mesh model of the Panda written at test time.
if(TARGET surgauto_robot)
  surgauto_add_test(test_robot_mesh SOURCES unit/test_robot_mesh.cpp support/mesh_model.cpp LIBS surgauto::robot surgauto::scene)
endif()
if(TARGET surgauto_robot AND TARGET surgauto)
  surgauto_add_test(test_robot_mesh_cli SOURCES unit/test_robot_mesh_cli.cpp support/mesh_model.cpp LIBS Eigen3::Eigen)
  target_compile_definitions(test_robot_mesh_cli PRIVATE SURGAUTO_EXE="$<TARGET_FILE:surgauto>")
  add_dependencies(test_robot_mesh_cli surgauto)
endif()
if(TARGET surgauto_robot AND TARGET surgauto_harness_lib AND TARGET surgauto_camera AND TARGET surgauto_knowledge)
  surgauto_add_test(test_scenario_robot SOURCES unit/test_scenario_robot.cpp support/mesh_model.cpp LIBS surgauto_harness_lib)
  surgauto_add_test(test_scenario_settings SOURCES unit/test_scenario_settings.cpp LIBS surgauto_harness_lib)
endif()

# Fuzz targets of the robot's files: the URDF and the self-collision skip list.
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.cmake)
if(TARGET surgauto_robot)
  surgauto_add_fuzz(fuzz_urdf SOURCES fuzz/fuzz_urdf.cpp LIBS surgauto::robot
    CORPUS ${SURGAUTO_FIXTURES_DIR}/robots/panda/panda.urdf ${SURGAUTO_FIXTURES_DIR}/fuzz/urdf
    MUTATIONS 3000 DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/dict/urdf.dict)
  surgauto_add_fuzz(fuzz_skip_list SOURCES fuzz/fuzz_skip_list.cpp LIBS surgauto::robot
    CORPUS ${SURGAUTO_FIXTURES_DIR}/robots/panda/self_collision_skip.txt MUTATIONS 20000
    DICT ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/dict/skip_list.dict)
endif()
