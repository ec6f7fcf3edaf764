# Every dependency comes from a Debian 12 package that scripts/bootstrap installs.
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# GenICam cameras (GigE Vision, USB3 Vision); aravis-0.8.pc requires libusb-1.0's .pc too.
pkg_check_modules(ARAVIS REQUIRED IMPORTED_TARGET aravis-0.8)
pkg_check_modules(LIBUSB REQUIRED IMPORTED_TARGET libusb-1.0)
# GPIO lines for the sync service: libgpiod 1.6, the v1 character-device API (DESIGN.md §8).
pkg_check_modules(GPIOD REQUIRED IMPORTED_TARGET libgpiod)
# OpenCV's image parts only: Debian's libopencv-dev, which carries the CMake config, would bring
# VTK and Qt, so the three component packages are found by hand as one target.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(livgm_opencv INTERFACE)
target_include_directories(livgm_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
foreach(component core imgproc imgcodecs)
    find_library(OPENCV_${component}_LIBRARY opencv_${component} REQUIRED)
    target_link_libraries(livgm_opencv INTERFACE ${OPENCV_${component}_LIBRARY})
endforeach()
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
