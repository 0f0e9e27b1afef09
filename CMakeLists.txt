cmake_minimum_required(VERSION 3.20)
# C is enabled only because PCL's segmentation config runs find_package(VTK), which needs
# MPI::MPI_C; with CXX alone the generate step fails. All of hoverguard is C++.
project(hoverguard VERSION 0.2.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
add_compile_options(-Wall -Wextra -Wpedantic)
# Every static target also goes into libhoverguard.so (cmake/HoverguardInstall.cmake), so all
# code is position independent; -fno-semantic-interposition keeps the inlining PIE code gets.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)

option(HOVERGUARD_BUILD_TESTS "Build the GoogleTest suite and benchmarks" ON)

# Instrumented builds, each in its own build folder: ASan + UBSan, and the libFuzzer harnesses.
include(cmake/Sanitizers.cmake)
include(cmake/Fuzzing.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# Headers are included by their path from the repository root: "control/chi_function.h".
set(HOVERGUARD_ROOT ${CMAKE_CURRENT_SOURCE_DIR})

add_subdirectory(control)
add_subdirectory(src)
add_subdirectory(sensing)
add_subdirectory(apps)

if(HOVERGUARD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Install rules, the CMake package and the .deb (cmake/HoverguardInstall.cmake).
include(cmake/HoverguardInstall.cmake)
