# Every find_package of the project, in one place. All come from Debian 12
# packages installed by scripts/install-deps.sh.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs ximgproc)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# Geometry processing (alpha shapes, alpha wrap, remeshing, booleans) and ray
# casting; nearest neighbours (header-only).
find_package(CGAL 5.5 REQUIRED)
find_package(embree 3 REQUIRED)
find_package(nanoflann REQUIRED)
# Screened Poisson reconstruction; Open3D's config needs fmt's target.
find_package(fmt REQUIRED)
# (no version: Debian 0.16.1 config accepts only an exact version match)
find_package(Open3D REQUIRED)
# Voxel and SDF baselines. Debian ships FindOpenVDB.cmake outside the default
# module path.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED)

# lib3mf 1.8 (Debian) ships a pkg-config file, no CMake config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)
# Boykov-Kolmogorov max-flow 3.0.5 (mvs/ alpha-expansion), pkg-config only too.
pkg_check_modules(MAXFLOW REQUIRED IMPORTED_TARGET maxflow)

# The `hairfab` Python module (python/): pybind11 in its FindPython mode, on
# Debian's interpreter, whose numpy, pytest and matplotlib the tests and
# examples use (a `python3` earlier on PATH, such as a pyenv shim, may lack
# them). numpy is needed at run time only (pybind11/numpy.h calls its C API
# through the interpreter), so it is checked by the tests, not here.
if(HAIRFAB_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the hairfab module")
  endif()
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 REQUIRED CONFIG)
endif()

if(HAIRFAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(HAIRFAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
