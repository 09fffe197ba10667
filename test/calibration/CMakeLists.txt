# Calibration tests (omni_calibration): the calibration file's text, checks
# and application against the fake robot of test/host, and the routine and
# fit on the simulated robot.
file(GLOB OMNI_CALIBRATION_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${OMNI_CALIBRATION_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  catkin_add_gtest(calibration_${name} ${source})
  target_link_libraries(calibration_${name} omni_calibration GTest::gtest_main)
  target_include_directories(calibration_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../host)
  target_compile_definitions(calibration_${name} PRIVATE OMNI_TEST_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
endforeach()
