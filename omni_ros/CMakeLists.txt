# omni_ros: the ROS 1 driver (omni_driver). The only part of the project that
# links roscpp; it is a thin edge over omni_host (no math here).
find_package(catkin REQUIRED COMPONENTS
  roscpp rosgraph_msgs geometry_msgs nav_msgs sensor_msgs std_srvs
  visualization_msgs diagnostic_msgs diagnostic_updater tf2_ros)

# Conversions and parameter checks: a small library of their own so that the
# gtest in test/ros can test them without a master.
add_library(omni_ros_edge STATIC
  src/conversions.cpp
  src/driver_params.cpp)
target_include_directories(omni_ros_edge PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_include_directories(omni_ros_edge SYSTEM PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(omni_ros_edge PUBLIC omni_host ${catkin_LIBRARIES})

add_executable(omni_driver
  src/omni_driver.cpp
  src/omni_driver_node.cpp)
target_link_libraries(omni_driver PRIVATE omni_ros_edge)

# Benchmark node: odom/tf rates and cmd_vel -> wheel set point latency
# (omni_ros/scripts/bench_driver.sh runs it next to the driver).
add_executable(omni_driver_bench bench/driver_bench.cpp)
target_include_directories(omni_driver_bench SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(omni_driver_bench PRIVATE ${catkin_LIBRARIES})

install(TARGETS omni_driver omni_driver_bench
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(PROGRAMS scripts/bench_driver.sh
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
install(DIRECTORY launch DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})
install(FILES ${PROJECT_SOURCE_DIR}/urdf/omni_robot.urdf
  DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/urdf)
