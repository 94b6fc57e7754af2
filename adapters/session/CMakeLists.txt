# surgauto::session: recorded sessions (every tick's core inputs, the settings and files the core
# ran with) and their replay through a fresh core, compared with golden outputs.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
add_library(surgauto_session src/session.cpp src/replay.cpp)
add_library(surgauto::session ALIAS surgauto_session)
set_target_properties(surgauto_session PROPERTIES EXPORT_NAME session OUTPUT_NAME surgauto_session)
target_include_directories(surgauto_session PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(surgauto_session PUBLIC surgauto::core surgauto::io surgauto::config
  PRIVATE $<BUILD_INTERFACE:PkgConfig::ZSTD> $<INSTALL_INTERFACE:zstd> $<BUILD_INTERFACE:surgauto_warnings>)
if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_session EXPORT surgautoTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
