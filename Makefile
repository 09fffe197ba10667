# omni_robot: the two commands a new user needs.
#   make demo   installs what is missing, builds, and runs the main job
#   make test   installs what is missing, builds, and runs the whole test suite
SHELL := /bin/bash
# Debian's catkin needs /usr/bin/python3 (a pyenv python3 on PATH lacks catkin_pkg).
export PATH := /usr/bin:/bin:/usr/sbin:/sbin:$(PATH)
export PYTHONNOUSERSITE := 1

BUILD_TYPE ?= Release
COLCON_BUILD_ARGS := --base-paths . --event-handlers console_direct- \
  --cmake-args -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=$(BUILD_TYPE)
BIN := install/omni_robot/lib/omni_robot

.PHONY: all deps build demo test bench clean

all: build

deps:
	@scripts/install_deps.sh

# Quiet build; on failure the end of the build log is shown.
build: deps
	@colcon build $(COLCON_BUILD_ARGS) || { tail -n 80 log/latest_build/omni_robot/stdout_stderr.log; exit 1; }

demo: build
	@$(BIN)/omni run install/omni_robot/share/omni_robot/config/waypoints/square.yaml --out out/demo

test: build
	@scripts/run_tests.sh

bench: build
	@$(BIN)/omni_bench --benchmark_min_time=0.2

clean:
	rm -rf build install log
