# Thin wrapper over CMake. `make demo` and `make test` each install missing
# Debian packages, configure and build into build/ incrementally, then run.
BUILD_DIR ?= build
BUILD_TYPE ?= Release
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=

.PHONY: all deps configure build demo test bench clean sanitize sanitize-io

all: build

deps:
	@bash scripts/install-deps.sh

$(BUILD_DIR)/CMakeCache.txt: | deps
	cmake -S . -B $(BUILD_DIR) -DCMAKE_BUILD_TYPE=$(BUILD_TYPE) $(CMAKE_FLAGS)

configure: deps $(BUILD_DIR)/CMakeCache.txt

build: configure
	cmake --build $(BUILD_DIR) -j $(JOBS)

# The demo builds what users run (the CLI and the Python module): a
# newcomer's first run does not wait for the test suite and the benchmarks.
demo: configure
	cmake --build $(BUILD_DIR) -j $(JOBS) --target hairfab_apps
	$(BUILD_DIR)/src/cli/hairfab demo -o demo_out

test: build
	cd $(BUILD_DIR) && ctest --output-on-failure -j $(JOBS)

bench: build
	bash scripts/run-bench.sh $(BUILD_DIR)

# ASan + UBSan build of everything, tests run under it.
sanitize:
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp $(MAKE) test BUILD_DIR=build-asan BUILD_TYPE=RelWithDebInfo CMAKE_FLAGS=-DHAIRFAB_SANITIZE=ON

# ASan + UBSan over the io tests only: every parser's truncation, bit-flip and
# absurd-count tests, in a build short enough for every CI run. UBSan stops at
# its first finding so that the run fails.
SANITIZE_IO_DIR ?= build-asan-io
sanitize-io: deps
	cmake -S . -B $(SANITIZE_IO_DIR) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHAIRFAB_SANITIZE=ON -DHAIRFAB_BUILD_BENCH=OFF $(CMAKE_FLAGS)
	cmake --build $(SANITIZE_IO_DIR) -j $(JOBS) --target io_test
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	  $(SANITIZE_IO_DIR)/src/hairfab/io_test

clean:
	rm -rf $(BUILD_DIR) demo_out
