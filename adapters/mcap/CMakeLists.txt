# surgauto::mcap: an MCAP file writer (zstd-compressed chunks, message and chunk indexes, a summary),
# the recording format Foxglove and rosbag2 read. Depends on zstd only.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
add_library(surgauto_mcap src/writer.cpp)
add_library(surgauto::mcap ALIAS surgauto_mcap)
set_target_properties(surgauto_mcap PROPERTIES EXPORT_NAME mcap OUTPUT_NAME surgauto_mcap)
target_include_directories(surgauto_mcap PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(surgauto_mcap PRIVATE $<BUILD_INTERFACE:PkgConfig::ZSTD> $<INSTALL_INTERFACE:zstd> $<BUILD_INTERFACE:surgauto_warnings>)
if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_mcap EXPORT surgautoTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
