# The simulated board: omni_fw::Hal over state the simulator writes and reads
# (omni_sim's Sitl connects it to the Bullet plant). Host only.
add_library(omni_fw_sim STATIC src/sim_hal.cpp)
target_include_directories(omni_fw_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(omni_fw_sim PUBLIC omni_fw_core omni_io)
set_target_properties(omni_fw_sim PROPERTIES POSITION_INDEPENDENT_CODE ON)
