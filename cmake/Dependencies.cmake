# Every find_package of the project, in one place. All come from Debian 12
# packages installed by scripts/install-deps.sh.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)

# lib3mf 1.8 (Debian) ships a pkg-config file, no CMake config.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIB3MF REQUIRED IMPORTED_TARGET lib3MF)

if(HAIRFAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(HAIRFAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
