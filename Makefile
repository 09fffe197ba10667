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

.PHONY: all deps build demo test test-sanitize lint fuzz bench clean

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

clean:
	rm -rf build install log build-sanitize install-sanitize log-sanitize
