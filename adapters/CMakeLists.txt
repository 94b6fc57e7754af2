# adapters/: everything that touches the world or a file format. One target per adapter so that
# a program links only what it uses (PCL and OpenCV stay out of what does not need them).
find_package(nlohmann_json 3.10 REQUIRED)
add_subdirectory(io)
add_subdirectory(scene)
add_subdirectory(mcap)       # the MCAP writer (Foxglove recordings): zstd only
if(SURGAUTO_WITH_KNOWLEDGE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/knowledge/CMakeLists.txt)
  add_subdirectory(knowledge)
  add_subdirectory(config)    # a ControllerConfig from files (ontology, DMPs, board)
  add_subdirectory(session)   # recorded sessions and their replay
endif()
if(SURGAUTO_WITH_ROBOT AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/robot/CMakeLists.txt)
  add_subdirectory(robot)
endif()
if(SURGAUTO_WITH_CAMERA AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/camera/CMakeLists.txt)
  add_subdirectory(camera)
endif()
if(SURGAUTO_WITH_SIM AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sim/CMakeLists.txt)
  add_subdirectory(sim)       # the physics world (MuJoCo): the plant and the judge
endif()
