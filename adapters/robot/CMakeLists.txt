# surgauto::robot: the Panda from a URDF (urdfdom; collision meshes read with assimp), kinematics, the FCL collision
# world with its certified swept-segment check, collision-free IK by seeded sampling + DLS, the
# joint-space planner (OMPL RRT-Connect), the joint reference (rate-limited joint targets) and the simulated plant (IK, planner) that drives a world.
find_package(urdfdom REQUIRED)
find_package(fcl REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(console_bridge REQUIRED)
# Collision meshes (STL, COLLADA, OBJ ...): Debian libassimp-dev.
find_package(assimp REQUIRED)
# OMPL (Debian libompl-dev) ships a config that sets variables, not a target. Its include list
# also holds /usr/include, which as -isystem would reorder the C library headers: left out.
find_package(ompl REQUIRED)
set(SURGAUTO_OMPL_INCLUDE_DIRS ${OMPL_INCLUDE_DIRS})
list(REMOVE_ITEM SURGAUTO_OMPL_INCLUDE_DIRS /usr/include)

add_library(surgauto_robot
  src/robot_model.cpp
  src/mesh.cpp
  src/kinematics.cpp
  src/collision_world.cpp
  src/collision_segment.cpp
  src/ik.cpp
  src/joint_planner.cpp
  src/joint_reference.cpp
  src/sim_plant.cpp
  src/grasp_checker.cpp
)
add_library(surgauto::robot ALIAS surgauto_robot)
set_target_properties(surgauto_robot PROPERTIES EXPORT_NAME robot OUTPUT_NAME surgauto_robot)
target_include_directories(surgauto_robot PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# OMPL's headers are not warning-clean under surgauto_warnings (-Wshadow ...): system includes.
target_include_directories(surgauto_robot SYSTEM PRIVATE ${SURGAUTO_OMPL_INCLUDE_DIRS})
target_link_libraries(surgauto_robot
  PUBLIC surgauto::core surgauto::io surgauto::scene Eigen3::Eigen
  PRIVATE fcl assimp::assimp urdfdom::urdfdom_model tinyxml2::tinyxml2 console_bridge::console_bridge ${OMPL_LIBRARIES}
          $<BUILD_INTERFACE:surgauto_warnings>)
# Where the fixtures (the default URDF) are when SURGAUTO_FIXTURES_DIR is not set at run time.
target_compile_definitions(surgauto_robot PRIVATE SURGAUTO_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_robot EXPORT surgautoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
