# Finds the dependencies. The numeric core (spsarl::core ... spsarl::policy) needs only Eigen, Random123 and
# Spectra; every other layer needs more (docs/internals.md, "Layers"):
#   check      fmt                     runlog      HDF5, fmt
#   config     toml++, fmt             checkpoint  Boost.Serialization, fmt
#   train, baselines  (config)         dist        MPI (train)
#   run        all of the above, nlohmann-json (the sweep manifest)
#   app, cli, the `spsarl` executable  CLI11, nlohmann-json (run, check)
#
# As the top-level project (SPSARL_REQUIRE_ALL, default ON there) a missing dependency stops
# configuration with the Debian package that provides it, because that is the only thing a
# user needs to know to fix it; `cmake/install-deps.sh` installs all of them. Included with
# add_subdirectory (default OFF), a missing optional dependency only leaves out the layers that
# need it, so a project that wants the core alone needs Eigen, Random123 and Spectra only.

option(SPSARL_REQUIRE_ALL "Fail when any dependency is missing (else build the layers that can be built)"
       ${PROJECT_IS_TOP_LEVEL})

# Sets SPSARL_HAVE_<name>. `required` packages are needed by the core.
macro(spsarl_find name debian_pkg required)
  find_package(${name} ${ARGN} QUIET)
  set(SPSARL_HAVE_${name} ${${name}_FOUND})
  if(NOT ${name}_FOUND AND (${required} OR SPSARL_REQUIRE_ALL))
    message(FATAL_ERROR
      "spsarl: dependency '${name}' not found. On Debian 12 install it with:\n"
      "  apt-get install -y ${debian_pkg}\n"
      "or run: sudo bash cmake/install-deps.sh")
  elseif(NOT ${name}_FOUND)
    message(STATUS "spsarl: ${name} not found (${debian_pkg}): the layers that need it are not built")
  endif()
endmacro()

spsarl_find(Eigen3 libeigen3-dev TRUE 3.4 NO_MODULE)
spsarl_find(Random123 librandom123-dev TRUE)  # cmake/FindRandom123.cmake: it ships no CMake package
spsarl_find(MPI "libopenmpi-dev openmpi-bin" FALSE COMPONENTS CXX)
spsarl_find(Boost libboost-serialization-dev FALSE 1.74 COMPONENTS serialization)
spsarl_find(HDF5 libhdf5-dev FALSE COMPONENTS C CXX)
spsarl_find(tomlplusplus libtomlplusplus-dev FALSE)
spsarl_find(CLI11 libcli11-dev FALSE)
spsarl_find(fmt libfmt-dev FALSE)
spsarl_find(nlohmann_json nlohmann-json3-dev FALSE)
spsarl_find(mujoco libmujoco-dev FALSE 2.2 CONFIG)
# Debian 12's mujoco::mujoco names /usr/include/libqhull_r/, which only libqhull-dev creates
# (MuJoCo's headers do not include it), and CMake refuses a target with a missing include path.
macro(spsarl_drop_missing_include_dirs target)
  get_target_property(_spsarl_dirs ${target} INTERFACE_INCLUDE_DIRECTORIES)
  set(_spsarl_kept "")
  foreach(_spsarl_dir IN LISTS _spsarl_dirs)
    if(EXISTS "${_spsarl_dir}")
      list(APPEND _spsarl_kept "${_spsarl_dir}")
    endif()
  endforeach()
  set_target_properties(${target} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_spsarl_kept}")
endmacro()
if(SPSARL_HAVE_mujoco)
  spsarl_drop_missing_include_dirs(mujoco::mujoco)
endif()

# Spectra (the iterative eigensolver of large reservoirs) is header-only on top of Eigen, ships
# no CMake package on Debian 12, and is used by the core's sources only (never its headers).
find_path(SPSARL_SPECTRA_INCLUDE_DIR Spectra/GenEigsSolver.h)
if(NOT SPSARL_SPECTRA_INCLUDE_DIR)
  message(FATAL_ERROR
    "spsarl: Spectra (Spectra/GenEigsSolver.h) not found. On Debian 12 install it with:\n"
    "  apt-get install -y libspectra-dev")
endif()
add_library(spsarl_spectra INTERFACE)
target_include_directories(spsarl_spectra SYSTEM INTERFACE ${SPSARL_SPECTRA_INCLUDE_DIR})

# Which layers can be built (src/CMakeLists.txt): each needs its own packages and the layers below.
set(SPSARL_HAVE_check ${SPSARL_HAVE_fmt})
if(SPSARL_HAVE_tomlplusplus AND SPSARL_HAVE_fmt)
  set(SPSARL_HAVE_config ON)
else()
  set(SPSARL_HAVE_config OFF)
endif()
set(SPSARL_HAVE_runlog OFF)
if(SPSARL_HAVE_HDF5 AND SPSARL_HAVE_fmt)
  set(SPSARL_HAVE_runlog ON)
endif()
set(SPSARL_HAVE_checkpoint OFF)
if(SPSARL_HAVE_Boost AND SPSARL_HAVE_fmt)
  set(SPSARL_HAVE_checkpoint ON)
endif()
set(SPSARL_HAVE_dist OFF)
if(SPSARL_HAVE_MPI AND SPSARL_HAVE_config)
  set(SPSARL_HAVE_dist ON)
endif()
set(SPSARL_HAVE_run OFF)
if(SPSARL_HAVE_dist AND SPSARL_HAVE_runlog AND SPSARL_HAVE_checkpoint AND SPSARL_HAVE_nlohmann_json)
  set(SPSARL_HAVE_run ON)
endif()
set(SPSARL_HAVE_app OFF)
if(SPSARL_HAVE_run AND SPSARL_HAVE_check AND SPSARL_HAVE_CLI11 AND SPSARL_HAVE_nlohmann_json)
  set(SPSARL_HAVE_app ON)
endif()

# Tests and benchmarks exercise the whole program.
if((SPSARL_BUILD_TESTS OR SPSARL_BUILD_BENCHMARKS) AND NOT SPSARL_HAVE_app)
  message(FATAL_ERROR "spsarl: the tests and benchmarks need every dependency; "
                      "configure with -DSPSARL_BUILD_TESTS=OFF -DSPSARL_BUILD_BENCHMARKS=OFF for the core alone")
endif()
if(SPSARL_BUILD_TESTS)
  spsarl_find(GTest "libgtest-dev libgmock-dev" TRUE)
  # The two-simulated-hosts MPI test (tests/dist/two_hosts.sh) builds network namespaces with
  # `ip`; without it the test is skipped, not failed.
  find_program(SPSARL_IP_COMMAND ip PATHS /usr/sbin /sbin)
  if(NOT SPSARL_IP_COMMAND)
    message(WARNING "spsarl: 'ip' not found: mpi.two_hosts will be skipped. On Debian 12 install it with:\n"
                    "  apt-get install -y iproute2")
  endif()
endif()
if(SPSARL_BUILD_BENCHMARKS)
  spsarl_find(benchmark libbenchmark-dev TRUE)
endif()
