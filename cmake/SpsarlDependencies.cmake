# Finds every required dependency; a missing one stops configuration with the Debian package
# that provides it, because that is the only thing a user needs to know to fix it.
# `cmake/install-deps.sh` installs all of them.

macro(spsarl_require name debian_pkg)
  find_package(${name} ${ARGN} QUIET)
  if(NOT ${name}_FOUND)
    message(FATAL_ERROR
      "spsarl: dependency '${name}' not found. On Debian 12 install it with:\n"
      "  apt-get install -y ${debian_pkg}\n"
      "or run: sudo bash cmake/install-deps.sh")
  endif()
endmacro()

spsarl_require(Eigen3 libeigen3-dev 3.4 NO_MODULE)
spsarl_require(MPI "libopenmpi-dev openmpi-bin" COMPONENTS CXX)
spsarl_require(Boost libboost-serialization-dev 1.74 COMPONENTS serialization)
spsarl_require(HDF5 libhdf5-dev COMPONENTS C CXX)
spsarl_require(tomlplusplus libtomlplusplus-dev)
spsarl_require(CLI11 libcli11-dev)
spsarl_require(fmt libfmt-dev)

# Random123 is header-only and ships no CMake package.
find_path(SPSARL_RANDOM123_INCLUDE_DIR Random123/philox.h)
if(NOT SPSARL_RANDOM123_INCLUDE_DIR)
  message(FATAL_ERROR
    "spsarl: Random123 (Random123/philox.h) not found. On Debian 12 install it with:\n"
    "  apt-get install -y librandom123-dev")
endif()
add_library(spsarl_random123 INTERFACE)
target_include_directories(spsarl_random123 SYSTEM INTERFACE ${SPSARL_RANDOM123_INCLUDE_DIR})

# Spectra (the iterative eigensolver of large reservoirs) is header-only on top of Eigen and
# ships no CMake package on Debian 12.
find_path(SPSARL_SPECTRA_INCLUDE_DIR Spectra/GenEigsSolver.h)
if(NOT SPSARL_SPECTRA_INCLUDE_DIR)
  message(FATAL_ERROR
    "spsarl: Spectra (Spectra/GenEigsSolver.h) not found. On Debian 12 install it with:\n"
    "  apt-get install -y libspectra-dev")
endif()
add_library(spsarl_spectra INTERFACE)
target_include_directories(spsarl_spectra SYSTEM INTERFACE ${SPSARL_SPECTRA_INCLUDE_DIR})

if(SPSARL_BUILD_TESTS)
  spsarl_require(GTest "libgtest-dev libgmock-dev")
  # The two-simulated-hosts MPI test (tests/dist/two_hosts.sh) builds network namespaces with
  # `ip`; without it the test is skipped, not failed.
  find_program(SPSARL_IP_COMMAND ip PATHS /usr/sbin /sbin)
  if(NOT SPSARL_IP_COMMAND)
    message(WARNING "spsarl: 'ip' not found: mpi.two_hosts will be skipped. On Debian 12 install it with:\n"
                    "  apt-get install -y iproute2")
  endif()
endif()
if(SPSARL_BUILD_BENCHMARKS)
  spsarl_require(benchmark libbenchmark-dev)
endif()
