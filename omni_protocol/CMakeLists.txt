# omni_protocol: protocol v1 between the host and the master microcontroller
# (docs/serial_protocol.md): COBS framing, CRC-16/CCITT, message layouts, the
# frame parser. No dependencies: the host backend (omni_serial) and the
# firmware (firmware/core, also built with arm-none-eabi-g++) share it.
add_library(omni_protocol STATIC
  src/protocol.cpp
  src/parser.cpp)
target_include_directories(omni_protocol PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
set_target_properties(omni_protocol PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The same constraints as on the microcontroller: a use of exceptions or RTTI
# in the protocol fails the host build too.
target_compile_options(omni_protocol PRIVATE -fno-exceptions -fno-rtti)
install(TARGETS omni_protocol ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(DIRECTORY include/omni_protocol DESTINATION ${CATKIN_GLOBAL_INCLUDE_DESTINATION})
