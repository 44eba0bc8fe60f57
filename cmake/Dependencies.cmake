# Every find_package of the project, in one place. All come from Debian 12
# packages installed by scripts/install-deps.sh.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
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

if(HAIRFAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(HAIRFAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
