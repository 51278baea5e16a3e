# A project of its own that uses an installed spsarl: one executable, `point_mass`, which is the
# spsarl command line plus the PointMassNoVel-v0 environment (point_mass.hpp).
#   cmake -S experiments/custom_env -B build/custom_env -DCMAKE_PREFIX_PATH=<spsarl prefix>
#   cmake --build build/custom_env
cmake_minimum_required(VERSION 3.22)
project(spsarl_custom_env LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# `cli` is spsarl::cli::run_cli and everything under it (MPI, HDF5, Boost, toml++, fmt, CLI11).
find_package(spsarl 0.1 REQUIRED COMPONENTS cli)

add_executable(point_mass main.cpp)
target_link_libraries(point_mass PRIVATE spsarl::cli)
# As spsarl itself: no fused multiply-add contraction, so the dynamics round the same way on
# every machine (ranks on different CPUs stay bit-identical).
target_compile_options(point_mass PRIVATE -ffp-contract=off)
