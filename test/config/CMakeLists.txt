# omni_config: the YAML reader every file goes through.
catkin_add_gtest(config_test_yaml_file test_yaml_file.cpp)
target_link_libraries(config_test_yaml_file omni_config GTest::gtest_main)
