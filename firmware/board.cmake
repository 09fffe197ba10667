# The release image: the firmware core (firmware/core/sources.cmake, the same
# sources the host's simulator runs) on the STM32 board HAL, and the bench
# image that measures the 1 kHz tick in QEMU instructions.
include(${OMNI_FW_REPO_ROOT}/firmware/core/sources.cmake)
add_library(omni_fw_core_arm STATIC ${OMNI_FW_CORE_SOURCES})
target_include_directories(omni_fw_core_arm PUBLIC ${OMNI_FW_CORE_INCLUDE_DIRS})
if(OMNI_FW_SCALAR STREQUAL "double")
  target_compile_definitions(omni_fw_core_arm PUBLIC OMNI_FW_DOUBLE)
endif()

add_library(omni_fw_board_hal STATIC
  stm32/board_hal.cpp
  stm32/boot_id.cpp
  stm32/followers_exti.cpp
  stm32/iwdg.cpp
  stm32/spi1.cpp
  stm32/timers.cpp)
target_link_libraries(omni_fw_board_hal PUBLIC omni_fw_board omni_fw_drivers omni_fw_core_arm)

omni_fw_image(omni_firmware stm32/main.cpp)
target_link_libraries(omni_firmware PRIVATE omni_fw_board_hal)

# Instruction count of the 1 kHz tick under QEMU -icount (bench/run_tick_bench.sh).
omni_fw_image(omni_tick_bench bench/tick_bench.cpp)
target_link_libraries(omni_tick_bench PRIVATE omni_fw_board_hal)
