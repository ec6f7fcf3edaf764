cmake_minimum_required(VERSION 3.25)
project(livgm VERSION 0.1.0 LANGUAGES CXX)

# The rig stack: one static library per module. What each target links is the module
# boundary of shared/DESIGN.md §2, so a forbidden include fails to link (or to find its header).

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(LIVGM_BUILD_TESTS "Build the GoogleTest suites and register them with ctest" ON)
option(LIVGM_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)

include(cmake/compiler_options.cmake)
include(cmake/dependencies.cmake)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(drivers)
add_subdirectory(sync)
add_subdirectory(recorder)
add_subdirectory(mapping)
add_subdirectory(apps)

include(cmake/install.cmake)

if(LIVGM_BUILD_BENCH)
    add_subdirectory(bench)
endif()

if(LIVGM_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
