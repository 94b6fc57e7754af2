# surgauto::scene: the board (table, pegs, rings, camera) read from YAML, shared by the robot and
# camera adapters and the simulation harness.
find_package(yaml-cpp REQUIRED)
add_library(surgauto_scene src/board.cpp)
add_library(surgauto::scene ALIAS surgauto_scene)
set_target_properties(surgauto_scene PROPERTIES EXPORT_NAME scene OUTPUT_NAME surgauto_scene)
target_include_directories(surgauto_scene PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(surgauto_scene PUBLIC surgauto::io Eigen3::Eigen yaml-cpp PRIVATE $<BUILD_INTERFACE:surgauto_warnings>)
if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_scene EXPORT surgautoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
