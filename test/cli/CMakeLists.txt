# Tests of the omni command: waypoint files, metrics, end-to-end runs.
foreach(name test_route test_metrics test_runs test_hardening test_plant test_calibration_option test_calibrate
    test_cli_style)
  catkin_add_gtest(cli_${name} ${name}.cpp)
  target_link_libraries(cli_${name} omni_cli_lib GTest::gtest_main)
  target_compile_definitions(cli_${name} PRIVATE
    OMNI_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config"
    OMNI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    OMNI_CLI_EXE="$<TARGET_FILE:omni>")
endforeach()
add_dependencies(cli_test_runs omni)
add_dependencies(cli_test_hardening omni)
add_dependencies(cli_test_plant omni)
add_dependencies(cli_test_calibration_option omni)
add_dependencies(cli_test_calibrate omni)
add_dependencies(cli_test_cli_style omni)
target_compile_definitions(cli_test_cli_style PRIVATE
  OMNI_TEST_PACKAGE_XML="${PROJECT_SOURCE_DIR}/package.xml")
target_link_libraries(cli_test_calibrate util)  # forkpty
# A calibration through the emulator takes ~40 s of wall time at 5x, the rest ~20 s.
set_tests_properties(_ctest_omni_robot_gtest_cli_test_calibrate PROPERTIES TIMEOUT 300)
