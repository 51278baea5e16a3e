# One library per layer, named as its folder: `spsarl::X` is built from `src/X/*.cpp` and its
# public headers are `include/spsarl/X/*.hpp` (with the umbrella `include/spsarl/X.hpp`). A
# layer's private headers sit beside its sources in `src/X/` and are never installed; code of the
# build reaches them as "X/name.hpp" (the PRIVATE include directory `src/`). Sources are globbed
# per folder so that a new file needs no CMake edit; the layering (who may link what) is what
# this file pins down:
#   core        shared value types and small utilities (hashes, return statistics, files)
#   rng         the keyed counter-based generator (header-only: Random123)
#   env         Gymnasium-exact environments, observation filters, the registry
#   optim       SPSA (ask/tell), gains, block layouts, Adam/RMSprop steps
#   policy      the policy types (ESN, deep ESN, GRU, LSTM, MLP, linear), heads and rollouts
#               core ... policy are the numeric core: Eigen + the standard library only
#   check       Gymnasium reference trajectories: CSV reading and parity checks (env)
#   config      TOML loading and validation (toml++)
#   train       the SPSA trainer loop, work items, the serial evaluator (policy + config)
#   baselines   ESN Q-learning, SARSA and actor-critic (train)
#   runlog      the HDF5 run logger (the only code that sees HDF5)
#   checkpoint  Boost.Serialization checkpoints (the only code that sees Boost)
#   dist        the MPI evaluator and sweeps (the only code that includes <mpi.h>)
#   run         the run layer: sessions (start, resume, log, checkpoints, stop), observers,
#               sweeps and the algorithm factory (above train, baselines, dist and the logs)
#   app         the `spsarl` commands: parsing and printing only (no public headers)
#   mujoco      Gymnasium's MuJoCo locomotion tasks (env; Debian's libmujoco-dev), registered by
#               the spsarl executable
#   cli         spsarl::cli::run_cli, the whole command line as one call (the `spsarl`
#               executable, src/bin/spsarl.cpp, and a user's own executable with extra environments)
# A layer whose dependencies were not found is left out (cmake/SpsarlDependencies.cmake), and
# every layer built is installed with its exported target spsarl::<layer> (cmake/SpsarlInstall.cmake).
function(spsarl_add_library name)
  cmake_parse_arguments(ARG "" "" "DIRS;SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(sources ${ARG_SOURCES})
  foreach(dir IN LISTS ARG_DIRS)
    file(GLOB dir_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp")
    list(APPEND sources ${dir_sources})
  endforeach()
  add_library(spsarl_${name} STATIC ${sources})
  target_include_directories(spsarl_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  # The flags and the header-only Spectra are build details: an installed static library's
  # link interface names only real dependencies.
  target_link_libraries(spsarl_${name} PUBLIC ${ARG_PUBLIC} PRIVATE $<BUILD_INTERFACE:spsarl_flags> ${ARG_PRIVATE})
  set_target_properties(spsarl_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME ${name}
                                                  OUTPUT_NAME spsarl_${name} UNITY_BUILD ${SPSARL_UNITY_BUILD})
  add_library(spsarl::${name} ALIAS spsarl_${name})
  set_property(GLOBAL APPEND PROPERTY SPSARL_LAYERS ${name})
endfunction()

configure_file(${PROJECT_SOURCE_DIR}/cmake/version.hpp.in
               ${PROJECT_BINARY_DIR}/generated/spsarl/version.hpp @ONLY)

spsarl_add_library(core DIRS core PUBLIC Eigen3::Eigen)
target_include_directories(spsarl_core PUBLIC $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated>)
# rng is header-only: an INTERFACE library, so that it is a layer a consumer can name.
add_library(spsarl_rng INTERFACE)
target_include_directories(spsarl_rng INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(spsarl_rng INTERFACE spsarl::core Random123::Random123)
set_target_properties(spsarl_rng PROPERTIES EXPORT_NAME rng)
add_library(spsarl::rng ALIAS spsarl_rng)
set_property(GLOBAL APPEND PROPERTY SPSARL_LAYERS rng)
spsarl_add_library(env DIRS env PUBLIC spsarl::rng)
spsarl_add_library(optim DIRS optim PUBLIC spsarl::rng)
spsarl_add_library(policy DIRS policy PUBLIC spsarl::env spsarl::optim PRIVATE $<BUILD_INTERFACE:spsarl_spectra>)

# The build's identity (spsarl/build_info.hpp): the git commit is looked up at configure time
# and again at every build (the target always runs; the file changes only with the commit).
set(SPSARL_BUILD_INFO_CPP ${PROJECT_BINARY_DIR}/generated/build_info.cpp)
set(SPSARL_GIT_COMMIT "" CACHE STRING "Git commit to report when building outside a checkout (default: unknown)")
set(spsarl_build_info_args
  -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DTEMPLATE=${PROJECT_SOURCE_DIR}/cmake/build_info.cpp.in
  -DOUTPUT=${SPSARL_BUILD_INFO_CPP} -DSPSARL_VERSION=${PROJECT_VERSION}
  "-DCOMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" -DSPSARL_GIT_COMMIT=${SPSARL_GIT_COMMIT})
execute_process(COMMAND ${CMAKE_COMMAND} ${spsarl_build_info_args} -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
                        -P ${PROJECT_SOURCE_DIR}/cmake/SpsarlBuildInfoScript.cmake
                COMMAND_ERROR_IS_FATAL ANY)
add_custom_target(spsarl_build_info
  COMMAND ${CMAKE_COMMAND} ${spsarl_build_info_args} -DBUILD_TYPE=$<CONFIG>
          -P ${PROJECT_SOURCE_DIR}/cmake/SpsarlBuildInfoScript.cmake
  BYPRODUCTS ${SPSARL_BUILD_INFO_CPP}
  COMMENT "Looking up the git commit" VERBATIM)
target_sources(spsarl_core PRIVATE ${SPSARL_BUILD_INFO_CPP})
add_dependencies(spsarl_core spsarl_build_info)
# GCC 12 reports -Wuse-after-free inside Spectra's UpperHessenbergEigen (an Eigen temporary freed
# and re-sized in one expression, inlined into esn.cpp): a false positive in a system header that
# the inliner moves into our file, where the system-header exemption no longer applies.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/policy/esn.cpp PROPERTIES COMPILE_OPTIONS -Wno-use-after-free)
endif()
# The fused gate loops select between computed values (tanh's clamp and small-argument cases).
# GCC vectorises a select only if it may evaluate both sides' comparisons unconditionally, which
# -fno-trapping-math allows: it changes no result (no reassociation, no contraction), only the
# assumption that an FP exception could be trapped, and nothing in spsarl traps them.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/policy/gate_kernels.cpp PROPERTIES COMPILE_OPTIONS
                            -fno-trapping-math)
# The environments are header code, compiled into every translation unit that steps them (the
# rollout, the baselines, gym-check), all with the same flags, so `spsarl gym-check` (CTest
# env.gym_check.*) checks the float32 rounding as training compiles it; numerics::round_f32 keeps
# the vectorizer from dropping it (../tests/data/README.md). (An earlier
# -fno-tree-slp-vectorize here never applied: set_source_files_properties takes no globs, and
# only gym-check's own file had it, so it checked a differently compiled env than training ran.
# GCC 12.2 at -O3 with the SLP vectorizer on is bit-exact against every reference trajectory.)

# Gymnasium parity checking (`spsarl gym-check`): CSV tooling, kept out of the numeric core.
if(SPSARL_HAVE_check)
  spsarl_add_library(check DIRS check PUBLIC spsarl::env PRIVATE fmt::fmt)
endif()
if(SPSARL_HAVE_config)
  spsarl_add_library(config DIRS config PUBLIC spsarl::policy PRIVATE tomlplusplus::tomlplusplus fmt::fmt)
  spsarl_add_library(train DIRS train PUBLIC spsarl::policy spsarl::config PRIVATE fmt::fmt)
  spsarl_add_library(baselines DIRS baselines PUBLIC spsarl::train PRIVATE fmt::fmt)
endif()
if(SPSARL_HAVE_runlog)
  spsarl_add_library(runlog DIRS runlog PUBLIC spsarl::optim PRIVATE HDF5::HDF5 fmt::fmt)
endif()
if(SPSARL_HAVE_checkpoint)
  spsarl_add_library(checkpoint DIRS checkpoint PUBLIC spsarl::core PRIVATE Boost::serialization fmt::fmt)
endif()
if(SPSARL_HAVE_dist)
  spsarl_add_library(dist DIRS dist PUBLIC spsarl::train PRIVATE MPI::MPI_CXX fmt::fmt)
endif()
if(SPSARL_HAVE_run)
  spsarl_add_library(run DIRS run
    PUBLIC spsarl::train spsarl::baselines spsarl::runlog spsarl::checkpoint spsarl::dist spsarl::config
    PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
endif()
if(SPSARL_HAVE_mujoco)
  include(${PROJECT_SOURCE_DIR}/cmake/SpsarlEmbedAssets.cmake)
  file(GLOB spsarl_mujoco_assets CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mujoco/assets/*.xml)
  spsarl_embed_assets(${PROJECT_BINARY_DIR}/generated/mujoco_assets.cpp ${spsarl_mujoco_assets})
  spsarl_add_library(mujoco DIRS mujoco SOURCES ${PROJECT_BINARY_DIR}/generated/mujoco_assets.cpp
                     PUBLIC spsarl::env PRIVATE mujoco::mujoco)
endif()
if(SPSARL_HAVE_app)
  # app/console.hpp includes <fmt/format.h>: fmt is part of app's interface.
  spsarl_add_library(app DIRS app PUBLIC spsarl::run spsarl::check fmt::fmt PRIVATE CLI11::CLI11
                    nlohmann_json::nlohmann_json)
  spsarl_add_library(cli DIRS cli PUBLIC spsarl::app PRIVATE CLI11::CLI11 fmt::fmt)
  add_executable(spsarl bin/spsarl.cpp)
  target_link_libraries(spsarl PRIVATE spsarl::cli spsarl_flags)
  if(SPSARL_HAVE_mujoco)  # the executable registers the locomotion tasks
    target_link_libraries(spsarl PRIVATE spsarl::mujoco)
    target_compile_definitions(spsarl PRIVATE SPSARL_HAVE_MUJOCO)
  endif()
  set_target_properties(spsarl PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
endif()

# The Python package `spsarl` (src/python/CMakeLists.txt): built when pybind11 is found (Debian's
# pybind11-dev and python3-pybind11), skipped with a message otherwise.
if(SPSARL_PYTHON AND SPSARL_HAVE_app)
  add_subdirectory(python)
endif()
