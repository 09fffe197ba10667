# A tiny downstream project: no catkin, no ROS, just find_package(omni_core).
cmake_minimum_required(VERSION 3.16)
project(omni_core_consumer LANGUAGES CXX)
find_package(omni_core 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE omni_core::omni_core)
