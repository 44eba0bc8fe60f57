cmake_minimum_required(VERSION 3.25)
project(hairfab VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the pipelines are compute-heavy and tests run them on real data.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HAIRFAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(HAIRFAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HAIRFAB_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(HAIRFAB_BUILD_PYTHON "Build the hairfab Python module (pybind11, numpy)" ON)

# Where the real hair files live (tests that need them skip when it is absent).
set(HAIRFAB_SHARED_DATA "${CMAKE_CURRENT_SOURCE_DIR}/../shared/data/hair" CACHE PATH
    "Folder with the real hair files (harolongo.data, sintel.tfx, Bangs_100.*)")

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Dependencies)
include(HairfabLayer)

if(HAIRFAB_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(src/hairfab)
add_subdirectory(src/cli)
if(HAIRFAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# What users run, the CLI and the Python module; `make demo` builds this
# and not the test suite or the benchmarks.
add_custom_target(hairfab_apps)
add_dependencies(hairfab_apps hairfab)
if(HAIRFAB_BUILD_PYTHON)
  add_dependencies(hairfab_apps hairfab_python)
endif()
if(HAIRFAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
