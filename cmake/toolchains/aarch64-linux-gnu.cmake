# Cross-compiling for the rig's computer (arm64, Jetson/RK3588 class) on a Debian 12 amd64 host:
# Debian's cross compiler (crossbuild-essential-arm64) against an arm64 Debian 12 tree that holds
# the -dev packages (scripts/cross-build arm64 makes it with debootstrap). A tree rather than
# multiarch: Debian 12's libyaml-cpp-dev and libopencv-imgcodecs-dev cannot be installed for two
# architectures at once, and apt would upgrade the host's libraries to match.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# The tree: -DLIVGM_ARM64_SYSROOT=DIR, else build/sysroot-arm64 (where the script puts it).
if(NOT LIVGM_ARM64_SYSROOT)
    get_filename_component(LIVGM_ARM64_SYSROOT "${CMAKE_CURRENT_LIST_DIR}/../../build/sysroot-arm64" ABSOLUTE)
endif()
list(APPEND CMAKE_TRY_COMPILE_PLATFORM_VARIABLES LIVGM_ARM64_SYSROOT)
if(NOT EXISTS "${LIVGM_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu/libc.so.6")
    message(FATAL_ERROR "no arm64 tree at ${LIVGM_ARM64_SYSROOT}: run scripts/cross-build arm64, which makes it")
endif()
set(CMAKE_SYSROOT "${LIVGM_ARM64_SYSROOT}")
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# The crt files and libc's own linker script are in the tree's multiarch directory.
set(CMAKE_C_FLAGS_INIT "-B${LIVGM_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu")
set(CMAKE_CXX_FLAGS_INIT "-B${LIVGM_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu")
set(CMAKE_FIND_ROOT_PATH "${LIVGM_ARM64_SYSROOT}")
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
# pkg-config reads the tree's .pc files and prefixes their paths with it.
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${LIVGM_ARM64_SYSROOT}")
set(ENV{PKG_CONFIG_LIBDIR} "${LIVGM_ARM64_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${LIVGM_ARM64_SYSROOT}/usr/share/pkgconfig")
# Test programs run under qemu-user with the tree as their root (gtest discovery uses this).
find_program(LIVGM_QEMU_AARCH64 qemu-aarch64)
if(LIVGM_QEMU_AARCH64)
    set(CMAKE_CROSSCOMPILING_EMULATOR "${LIVGM_QEMU_AARCH64};-L;${LIVGM_ARM64_SYSROOT}")
endif()
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
