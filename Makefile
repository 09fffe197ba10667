# omni_robot: the two commands a new user needs.
#   make demo   installs what is missing, builds, and runs the main job
#   make test   installs what is missing, builds, and runs the whole test suite
SHELL := /bin/bash
# Debian's catkin needs /usr/bin/python3 (a pyenv python3 on PATH lacks catkin_pkg).
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export PYTHONNOUSERSITE := 1

BUILD_TYPE ?= Release
COLCON_BUILD_ARGS := --base-paths . \
  --cmake-args -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) \
  --event-handlers console_direct+
BIN := install/omni_robot/lib/omni_robot

.PHONY: all deps build demo test bench clean

all: build

deps:
	@scripts/install_deps.sh

build: deps
	@colcon build $(COLCON_BUILD_ARGS)

demo: build
	@$(BIN)/omni run install/omni_robot/share/omni_robot/config/waypoints/square.yaml --out out/demo

test: build
	@scripts/run_tests.sh

bench: build
	@$(BIN)/omni_bench --benchmark_min_time=0.2

clean:
	rm -rf build install log
