# A tiny project that uses an installed surgauto through find_package (tests/consumer/run.cmake).
cmake_minimum_required(VERSION 3.22)
project(surgauto_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(surgauto 0.1 REQUIRED COMPONENTS core config session)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE surgauto::core surgauto::config surgauto::session)
target_compile_definitions(consumer PRIVATE SURGAUTO_FIXTURES="${surgauto_FIXTURES_DIR}")
