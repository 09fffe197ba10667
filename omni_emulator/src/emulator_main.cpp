// omni_mcu_emulator: the same entry point as `omni mcu-emulator`.
#include "omni_emulator/mcu_emulator.hpp"

int main(int argc, char** argv) { return omni::sim::runMcuEmulatorCli(argc, argv); }
