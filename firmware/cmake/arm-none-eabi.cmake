# CMake toolchain file for the STM32F405 (Cortex-M4F) with Debian's
# gcc-arm-none-eabi + libnewlib-arm-none-eabi + libstdc++-arm-none-eabi-newlib.
# Used by firmware/CMakeLists.txt (make firmware); not by the catkin build.
set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(CMAKE_C_COMPILER arm-none-eabi-gcc)
set(CMAKE_CXX_COMPILER arm-none-eabi-g++)
set(CMAKE_ASM_COMPILER arm-none-eabi-gcc)
set(CMAKE_OBJCOPY arm-none-eabi-objcopy CACHE FILEPATH "objcopy")
set(CMAKE_SIZE arm-none-eabi-size CACHE FILEPATH "size")

# A bare-metal compiler cannot link a test program without our linker script.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

# Cortex-M4 with the single-precision FPU (fpv4-sp-d16), hard-float ABI: the
# multilib thumb/v7e-m+fp/hard of newlib and libstdc++.
set(OMNI_FW_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16")
set(CMAKE_C_FLAGS_INIT "${OMNI_FW_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${OMNI_FW_CPU_FLAGS}")
set(CMAKE_ASM_FLAGS_INIT "${OMNI_FW_CPU_FLAGS}")
set(CMAKE_EXE_LINKER_FLAGS_INIT "${OMNI_FW_CPU_FLAGS} -nostartfiles -Wl,--gc-sections")

set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
