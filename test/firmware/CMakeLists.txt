# Firmware tests (issue 10): the portable drivers compiled for the host
# against fakes, and the firmware image itself (size budget, QEMU).
add_library(omni_fw_drivers_host STATIC ${PROJECT_SOURCE_DIR}/firmware/drivers/src/mpu9250.cpp)
target_include_directories(omni_fw_drivers_host PUBLIC ${PROJECT_SOURCE_DIR}/firmware/drivers/include)

foreach(name test_counter_extender test_hbridge test_mpu9250)
  catkin_add_gtest(firmware_${name} ${name}.cpp)
  target_link_libraries(firmware_${name} omni_fw_drivers_host GTest::gtest_main)
  target_include_directories(firmware_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()

# The release image (built by `make firmware`, which `make test` runs first)
# within 64 KiB of flash and 16 KiB of RAM.
set(OMNI_FIRMWARE_ELF ${PROJECT_SOURCE_DIR}/firmware/build/omni_firmware.elf)
add_test(NAME firmware_size_budget
  COMMAND ${PROJECT_SOURCE_DIR}/firmware/check_size.sh ${OMNI_FIRMWARE_ELF} 65536 16384)
