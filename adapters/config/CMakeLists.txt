# surgauto::config: a ControllerConfig from the files a user has (ontology, DMP files, board),
# without the harness; the same from texts for session replay.
add_library(surgauto_config src/controller_files.cpp)
add_library(surgauto::config ALIAS surgauto_config)
set_target_properties(surgauto_config PROPERTIES EXPORT_NAME config OUTPUT_NAME surgauto_config)
target_include_directories(surgauto_config PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(surgauto_config PUBLIC surgauto::core surgauto::io surgauto::scene surgauto::knowledge
  PRIVATE $<BUILD_INTERFACE:surgauto_warnings>)
if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_config EXPORT surgautoTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
