# Firmware of the master microcontroller (STM32F405, Cortex-M4F): a
# standalone arm-none-eabi project, NOT part of the catkin build.
#   cmake -S firmware -B firmware/build -DCMAKE_TOOLCHAIN_FILE=firmware/cmake/arm-none-eabi.cmake
# or simply `make firmware` at the repository root (docs/firmware.md).
cmake_minimum_required(VERSION 3.16)
if(NOT CMAKE_TOOLCHAIN_FILE)
  set(CMAKE_TOOLCHAIN_FILE ${CMAKE_CURRENT_LIST_DIR}/cmake/arm-none-eabi.cmake CACHE FILEPATH "toolchain")
endif()
project(omni_firmware LANGUAGES C CXX ASM)

if(NOT CMAKE_BUILD_TYPE)
  # -O2: the tick costs ~30 % fewer instructions than at -Os for 4 KiB more flash.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# The scalar of the wheel loops: float (the M4F's FPU is single precision) or
# double (software floating point, for the side-by-side cost figure).
set(OMNI_FW_SCALAR float CACHE STRING "Scalar type of the firmware core: float or double")
set_property(CACHE OMNI_FW_SCALAR PROPERTY STRINGS float double)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
add_compile_options(-Wall -Wextra -Wpedantic -Werror
  -ffunction-sections -fdata-sections
  $<$<COMPILE_LANGUAGE:CXX>:-fno-exceptions>
  $<$<COMPILE_LANGUAGE:CXX>:-fno-rtti>
  $<$<COMPILE_LANGUAGE:CXX>:-fno-threadsafe-statics>
  $<$<COMPILE_LANGUAGE:CXX>:-fno-use-cxa-atexit>)
# Promoting a float to double silently costs ~30x on the M4F: make it an
# error in the single-precision build.
if(OMNI_FW_SCALAR STREQUAL "float")
  add_compile_options(-Wdouble-promotion)
endif()

set(LINKER_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/stm32/stm32f405.ld)
set(OMNI_FW_REPO_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/.. CACHE PATH "Repository root (firmware core and protocol sources)")

# Portable drivers (also compiled for the host by test/firmware).
add_library(omni_fw_drivers STATIC drivers/src/mpu9250.cpp)
# The drivers scale raw readings with the protocol's LSB constants (header only).
target_include_directories(omni_fw_drivers PUBLIC drivers/include ${OMNI_FW_REPO_ROOT}/omni_protocol/include)

# Board support: start-up, clocks, USART1, SysTick (no firmware core needed).
add_library(omni_fw_board STATIC
  stm32/clock.cpp
  stm32/usart1.cpp
  stm32/systick.cpp
  stm32/cxx_support.cpp)
target_link_libraries(omni_fw_board PUBLIC omni_fw_drivers)
target_include_directories(omni_fw_board PUBLIC stm32)

# Links one firmware image: the vector table/start-up object must be linked
# whole (it is referenced only by the linker script's ENTRY and KEEP).
function(omni_fw_image name)
  add_executable(${name} stm32/startup.cpp ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX ".elf" LINK_DEPENDS ${LINKER_SCRIPT})
  target_link_options(${name} PRIVATE -T${LINKER_SCRIPT} -Wl,-Map=${name}.map --specs=nano.specs)
  target_link_libraries(${name} PRIVATE omni_fw_board)
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_OBJCOPY} -O binary $<TARGET_FILE:${name}> ${name}.bin
    COMMENT "${name}.bin")
endfunction()

omni_fw_image(omni_smoke stm32/smoke_main.cpp)

if(EXISTS ${OMNI_FW_REPO_ROOT}/firmware/core/sources.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/board.cmake)
else()
  # Until the firmware core exists, the release image is the smoke app.
  omni_fw_image(omni_firmware stm32/smoke_main.cpp)
endif()

# The processor-in-the-loop image (docs/firmware.md "Processor in the loop"):
# the same core, start-up, clocks, SysTick and USART1 host link, with the
# sensors and actuators on a plant link (USART2) for `omni mcu-emulator
# --firmware`. QEMU only.
add_library(omni_fw_pil_hal STATIC stm32/pil_board_hal.cpp stm32/usart2.cpp)
target_link_libraries(omni_fw_pil_hal PUBLIC omni_fw_board omni_fw_core_arm)
omni_fw_image(omni_firmware_pil stm32/pil_main.cpp)
target_link_libraries(omni_firmware_pil PRIVATE omni_fw_pil_hal omni_fw_board_hal)
