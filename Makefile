# Thin wrapper over CMake. `make demo` and `make test` each install missing
# Debian packages, configure and build into build/ incrementally, then run.
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test bench clean sanitize

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The demo needs the CLI only: a newcomer's first run does not wait for the
# test suite and the benchmarks to compile.
demo: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target hairfab
	$(BUILD_DIR)/src/cli/hairfab demo -o demo_out

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	bash scripts/run-bench.sh $(BUILD_DIR)

# ASan + UBSan build of everything, tests run under it.
sanitize:
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp $(MAKE) test BUILD_DIR=build-asan BUILD_TYPE=RelWithDebInfo CMAKE_FLAGS=-DHAIRFAB_SANITIZE=ON

clean:
	rm -rf $(BUILD_DIR) demo_out
