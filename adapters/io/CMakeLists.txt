# surgauto::io: file formats of the motion layer (demonstration and trajectory CSV, DMP JSON),
# exact number formatting, and the InputError that names file, line and column.
add_library(surgauto_io
  src/number_format.cpp
  src/input_error.cpp
  src/csv.cpp
  src/dmp_json.cpp
  src/settings_text.cpp
  src/read_file.cpp
)
add_library(surgauto::io ALIAS surgauto_io)
set_target_properties(surgauto_io PROPERTIES EXPORT_NAME io OUTPUT_NAME surgauto_io)
target_include_directories(surgauto_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(surgauto_io PUBLIC surgauto::core PRIVATE nlohmann_json::nlohmann_json $<BUILD_INTERFACE:surgauto_warnings>)
if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_io EXPORT surgautoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
