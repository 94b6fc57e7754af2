# surgauto::camera: the simulated RGB-D camera of the peg-and-ring board (analytic ray casting,
# D415-like depth noise), frame files (PCD + PNG + camera JSON), and the paper's PCL/OpenCV
# perception (plane, clusters, ring/peg classification, colour id, ring pose, grasp point, peg
# calibration, colour tracking of the held ring, annotated picture).
# PCL: VTK off (its MPI target breaks generation), no pcl_io (pulls VTK/OpenNI at run time): the
# PCD reader/writer is our own. PCL headers are included only by src/perceive.cpp.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED COMPONENTS common filters segmentation search kdtree octree sample_consensus)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(surgauto_camera
  src/gripper.cpp
  src/render.cpp
  src/colour_class.cpp
  src/frame_io.cpp
  src/ring_model.cpp
  src/perceive.cpp
  src/track.cpp
  src/annotate.cpp
  src/percept_json.cpp
  src/camera_stage.cpp
  src/simulated_camera.cpp
  src/grasp_candidates.cpp
)
add_library(surgauto::camera ALIAS surgauto_camera)
set_target_properties(surgauto_camera PROPERTIES EXPORT_NAME camera OUTPUT_NAME surgauto_camera)
target_include_directories(surgauto_camera PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(surgauto_camera SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(surgauto_camera
  PUBLIC surgauto::core surgauto::scene surgauto::io Eigen3::Eigen
  PRIVATE pcl_common pcl_filters pcl_segmentation pcl_search pcl_kdtree pcl_octree pcl_sample_consensus
          opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json
          $<BUILD_INTERFACE:surgauto_warnings>)
if(SURGAUTO_INSTALL)
  install(TARGETS surgauto_camera EXPORT surgautoTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endif()
