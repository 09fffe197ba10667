# ROS driver tests (omni_ros, docs/ros.md). Pure gtests (no master) and rostests (rostest
# starts its own master). The rostests run the driver in simulation, paced
# to real time; together they take about a minute.
find_package(catkin REQUIRED COMPONENTS roscpp rostest tf2_ros urdf
  geometry_msgs nav_msgs sensor_msgs std_srvs diagnostic_msgs dynamic_reconfigure)

catkin_add_gtest(ros_test_conversions test_conversions.cpp)
target_link_libraries(ros_test_conversions omni_ros_edge GTest::gtest_main)

catkin_add_gtest(ros_test_urdf_matches_config test_urdf_matches_config.cpp)
target_include_directories(ros_test_urdf_matches_config SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(ros_test_urdf_matches_config omni_ros_edge omni_sim ${catkin_LIBRARIES} GTest::gtest_main)
target_compile_definitions(ros_test_urdf_matches_config PRIVATE
  OMNI_URDF_FILE="${PROJECT_SOURCE_DIR}/urdf/omni_robot.urdf"
  OMNI_CHASSIS_STL="${PROJECT_SOURCE_DIR}/urdf/meshes/chassis.stl"
  OMNI_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")

foreach(t driver_sim bad_param two_robots driver_shutdown teleop)
  add_rostest_gtest(ros_test_${t} ${t}.test test_${t}.cpp)
  target_include_directories(ros_test_${t} SYSTEM PRIVATE ${catkin_INCLUDE_DIRS})
  target_include_directories(ros_test_${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(ros_test_${t} ${catkin_LIBRARIES} GTest::gtest)
  # omni_robot/SetPose.h (generate_messages at the top level)
  target_include_directories(ros_test_${t} SYSTEM PRIVATE ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION})
  add_dependencies(ros_test_${t} omni_driver ${PROJECT_NAME}_generate_messages_cpp)
endforeach()
target_compile_definitions(ros_test_driver_shutdown PRIVATE OMNI_DRIVER_EXECUTABLE="$<TARGET_FILE:omni_driver>"
  OMNI_MCU_EMULATOR_PATH="$<TARGET_FILE:omni_mcu_emulator>")
add_dependencies(ros_test_driver_shutdown omni_mcu_emulator)
# omni_teleop through a real terminal (tmux) against the sim driver.
target_compile_definitions(ros_test_teleop PRIVATE OMNI_TELEOP="${PROJECT_SOURCE_DIR}/omni_ros/scripts/omni_teleop")
# Two drivers in this one process: the test links the driver itself.
add_rostest_gtest(ros_test_two_drivers_in_process two_drivers_in_process.test
  test_two_drivers_in_process.cpp)
target_include_directories(ros_test_two_drivers_in_process PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ros_test_two_drivers_in_process omni_ros_driver GTest::gtest)
target_compile_definitions(ros_test_two_drivers_in_process PRIVATE
  OMNI_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
target_compile_definitions(ros_test_bad_param PRIVATE OMNI_DRIVER_EXECUTABLE="$<TARGET_FILE:omni_driver>"
  OMNI_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
