# `omni probe` against `omni mcu-emulator` and its failure exits.
if(TARGET omni)
  catkin_add_gtest(firmware_test_probe test_probe.cpp)
  set_tests_properties(_ctest_omni_robot_gtest_firmware_test_probe PROPERTIES TIMEOUT 120)
  target_link_libraries(firmware_test_probe GTest::gtest_main)
  target_compile_definitions(firmware_test_probe PRIVATE OMNI_CLI_PATH="$<TARGET_FILE:omni>")
  add_dependencies(firmware_test_probe omni)
endif()
