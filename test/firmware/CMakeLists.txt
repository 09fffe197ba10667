# Firmware core unit tests against a fake board (no Bullet, no pty).
file(GLOB OMNI_FW_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(source ${OMNI_FW_TEST_SOURCES})
  get_filename_component(name ${source} NAME_WE)
  catkin_add_gtest(firmware_${name} ${source})
  target_link_libraries(firmware_${name} omni_fw_core GTest::gtest_main)
  target_include_directories(firmware_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()

# The board side (fwbsp): drivers against fakes, the image in QEMU.
add_subdirectory(drivers)
add_subdirectory(qemu)
add_subdirectory(probe)

# `make flash`'s FLASH_TOOL / PORT / FLASH_BAUD checks (nothing is flashed).
add_test(NAME firmware_flash_settings
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/flash_settings.sh ${PROJECT_SOURCE_DIR})
