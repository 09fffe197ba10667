# Host layer tests (omni_host): the drive loop against a fake backend and a
# fake clock (no Bullet, no pty, no ROS), and `omni run` under signals.
file(GLOB OMNI_HOST_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${OMNI_HOST_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  if(name STREQUAL "test_run_signals" AND NOT TARGET omni)
    continue()  # needs the omni command
  endif()
  catkin_add_gtest(host_${name} ${source})
  target_link_libraries(host_${name} omni_host GTest::gtest_main)
  target_include_directories(host_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(host_${name} PRIVATE OMNI_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endforeach()
if(TARGET host_test_run_signals)
  target_compile_definitions(host_test_run_signals PRIVATE OMNI_CLI_EXE="$<TARGET_FILE:omni>")
  add_dependencies(host_test_run_signals omni)
  set_tests_properties(_ctest_omni_robot_gtest_host_test_run_signals PROPERTIES TIMEOUT 180)
endif()
