# Robot adapter tests: URDF loading, kinematics against the DH table, FCL collisions, the
# certified segment check, IK, the joint-space planner, the simulated arm, the ik/fk command line.
if(TARGET surgauto_robot)
  surgauto_add_test(test_robot_model SOURCES unit/test_robot_model.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_kinematics SOURCES unit/test_robot_kinematics.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_collision SOURCES unit/test_robot_collision.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_segment SOURCES unit/test_robot_segment.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_ik SOURCES unit/test_robot_ik.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_planner SOURCES unit/test_robot_planner.cpp LIBS surgauto::robot)
  surgauto_add_test(test_robot_arm SOURCES unit/test_robot_arm.cpp LIBS surgauto::robot)
  if(TARGET surgauto)
    surgauto_add_test(test_robot_cli SOURCES unit/test_robot_cli.cpp LIBS surgauto::robot)
    target_compile_definitions(test_robot_cli PRIVATE SURGAUTO_EXE="$<TARGET_FILE:surgauto>")
    add_dependencies(test_robot_cli surgauto)
  endif()
endif()

# Collision meshes and tool links (issue 12): a mesh model of the Panda written at test time.
if(TARGET surgauto_robot)
  surgauto_add_test(test_robot_mesh SOURCES unit/test_robot_mesh.cpp support/mesh_model.cpp LIBS surgauto::robot surgauto::scene)
endif()
