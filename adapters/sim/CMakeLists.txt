# surgauto::sim: the physics world (MuJoCo, Debian libmujoco-dev 2.2.2): the board's table, pegs
# and rings as rigid bodies, a gripper that holds by friction, and the verdict read from the
# physics state. Apart from the robot adapter: the world is what a real robot would meet.
find_package(mujoco 2.2 REQUIRED CONFIG)
if(NOT TARGET surgauto_robot)
  message(FATAL_ERROR "surgauto::sim builds the arm from robot::RobotModel: it needs SURGAUTO_WITH_ROBOT")
endif()
add_library(surgauto_sim
  src/physics_settings.cpp
  src/world_builder.cpp
  src/sim_world.cpp
  src/verdict.cpp
  src/physics_arm.cpp
)
add_library(surgauto::sim ALIAS surgauto_sim)
set_target_properties(surgauto_sim PROPERTIES EXPORT_NAME sim OUTPUT_NAME surgauto_sim)
target_include_directories(surgauto_sim PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# mujoco PUBLIC: SimWorld::model()/data() hand out MuJoCo's own structs; robot PUBLIC: the world
# is built from its RobotModel.
target_link_libraries(surgauto_sim PUBLIC surgauto::scene surgauto::robot Eigen3::Eigen mujoco::mujoco
  PRIVATE surgauto::fp_rules $<BUILD_INTERFACE:surgauto_warnings>)
if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_sim EXPORT surgautoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
