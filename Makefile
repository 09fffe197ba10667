# omni_robot: the two commands a new user needs.
#   make demo   installs what is missing, builds, and runs the main job
#   make test   installs what is missing, builds, and runs the whole test suite
SHELL := /bin/bash
# Debian's catkin needs /usr/bin/python3 (a pyenv python3 on PATH lacks catkin_pkg).
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export PYTHONNOUSERSITE := 1

BUILD_TYPE ?= Release
COLCON_BUILD_ARGS := --base-paths . --event-handlers console_direct- \
  --cmake-args -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON
BIN := install/omni_robot/lib/omni_robot

.PHONY: all deps build demo test test-sanitize lint fuzz bench clean firmware firmware-bench flash

all: build

deps:
	@scripts/install_deps.sh

# Quiet build; on failure the end of the build log is shown.
build: deps
	@colcon build $(COLCON_BUILD_ARGS) || { tail -n 80 log/latest_build/omni_robot/stdout_stderr.log; exit 1; }

demo: build
	@scripts/demo.sh out/demo

test: build firmware
	@scripts/run_tests.sh

# The whole suite under ASan + UBSan (+ float-cast-overflow), in build-sanitize/.
test-sanitize: deps
	@scripts/test_sanitize.sh

# clang-tidy 14 (.clang-tidy) over every source file of the build; zero warnings.
lint: build
	@scripts/lint.sh

# Every libFuzzer target for FUZZ_SECONDS each (default 60).
FUZZ_SECONDS ?= 60
fuzz: deps
	@fuzz/run_fuzz.sh $(FUZZ_SECONDS)

bench: build
	@$(BIN)/omni_bench --benchmark_min_time=0.2

# Firmware of the STM32F405 master MCU (docs/firmware.md): a standalone
# arm-none-eabi CMake project; prints the image size. OMNI_FW_SCALAR=double
# builds the core in double precision (for the cost comparison).
FW_BUILD := firmware/build
OMNI_FW_SCALAR ?= float
FW_BUILD_TYPE ?= Release
firmware: deps
	@cmake -S firmware -B $(FW_BUILD) -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake \
	  -DCMAKE_BUILD_TYPE=$(FW_BUILD_TYPE) -DOMNI_FW_SCALAR=$(OMNI_FW_SCALAR) >/dev/null
	@set -o pipefail; cmake --build $(FW_BUILD) -j2 -- --no-print-directory | { grep -vE '^\[|^omni_.*\.bin$$' || true; }
	@arm-none-eabi-size $(FW_BUILD)/omni_firmware.elf

# Instructions per 1 kHz tick in QEMU (-icount shift=0), float and double builds.
firmware-bench: deps
	@firmware/bench/run_tick_bench.sh

# Writes the image to a board through an ST-LINK (st-flash from stlink-tools;
# FLASH_TOOL=openocd uses OpenOCD's stlink + stm32f4x scripts instead), or
# FLASH_TOOL=stm32flash PORT=/dev/ttyUSB0 through the STM32's serial
# bootloader on USART1 (BOOT0 high; docs/firmware.md "Flashing").
# FLASH_TOOL, PORT and FLASH_BAUD reach firmware/flash.sh in its environment
# only, unexpanded ($(value): neither make nor a shell parses them); it checks
# them. Untested on hardware here.
FLASH_TOOL ?= st-flash
PORT ?=
FLASH_BAUD ?= 115200
# Neither exported as given nor handed to sub-makes (the firmware build's):
# make would expand a command-line value to pass it on.
unexport FLASH_TOOL PORT FLASH_BAUD
MAKEOVERRIDES := $(filter-out FLASH_TOOL=% PORT=% FLASH_BAUD=%,$(value MAKEOVERRIDES))
flash: export OMNI_FLASH_TOOL = $(value FLASH_TOOL)
flash: export OMNI_FLASH_PORT = $(value PORT)
flash: export OMNI_FLASH_BAUD = $(value FLASH_BAUD)
flash: export OMNI_FW_BUILD = $(FW_BUILD)
flash: firmware
	@firmware/flash.sh

clean:
	rm -rf build install log build-sanitize install-sanitize log-sanitize build-switches build-fuzz $(FW_BUILD) firmware/build-double
