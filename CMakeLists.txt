# spsarl: distributed SPSA training of echo-state-network policies (Ramamurthy et al., ICANN 2018).
cmake_minimum_required(VERSION 3.22)
# C is enabled because FindHDF5 probes the C library before the C++ one.
project(spsarl VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Included with add_subdirectory, spsarl builds its libraries only (and the layers whose
# dependencies are found: cmake/SpsarlDependencies.cmake); as the top-level project, everything.
option(SPSARL_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(SPSARL_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(SPSARL_INSTALL "Generate the install rules and the CMake package (cmake/SpsarlInstall.cmake)" ${PROJECT_IS_TOP_LEVEL})
option(SPSARL_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(SPSARL_FUZZ "Build the libFuzzer targets of tests/fuzz (clang; the fuzz preset)" OFF)
option(SPSARL_PYTHON "Build the Python package spsarl when pybind11 is found (src/python)" ${PROJECT_IS_TOP_LEVEL})
# Unity build of the libraries (src/ only): each layer's files are compiled in batches, so Eigen,
# toml++, CLI11 and fmt are parsed once per batch instead of once per file. It takes the spsarl
# binary's compile time down by about 40 % (docs/testing.md#build-time). The release preset
# turns it on; dev, asan and fuzz compile every file alone, which keeps each file's includes honest.
option(SPSARL_UNITY_BUILD "Compile the libraries in unity batches" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(SpsarlCompilerFlags)
include(SpsarlDependencies)

add_subdirectory(src)
if(SPSARL_INSTALL)
  include(SpsarlInstall)
endif()

if(SPSARL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPSARL_BUILD_BENCHMARKS)
  add_subdirectory(experiments/benchmarks)
endif()
if(SPSARL_FUZZ)
  enable_testing()
  add_subdirectory(tests/fuzz)
endif()
