# The portable firmware drivers (firmware/drivers) compiled for the host,
# tested against fakes: encoder extension, H-bridge mapping, MPU-9250.
add_library(omni_fw_drivers_host STATIC ${PROJECT_SOURCE_DIR}/firmware/drivers/src/mpu9250.cpp)
target_include_directories(omni_fw_drivers_host PUBLIC ${PROJECT_SOURCE_DIR}/firmware/drivers/include
  ${PROJECT_SOURCE_DIR}/omni_protocol/include)

foreach(name test_counter_extender test_hbridge test_mpu9250 test_quadrature_decoder)
  catkin_add_gtest(firmware_${name} ${name}.cpp)
  target_link_libraries(firmware_${name} omni_fw_drivers_host omni_core GTest::gtest_main)
  target_include_directories(firmware_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
