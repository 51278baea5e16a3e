# libFuzzer targets for the readers of untrusted input (issue 10): the TOML config loader with
# --set overrides, the checkpoint reader, the gym-reference CSV reader and the HDF5 run-log
# reader behind --resume. Built by the `fuzz` preset (clang-14, SPSARL_FUZZ=ON): the libraries
# get -fsanitize=fuzzer-no-link,address,undefined (cmake/SpsarlCompilerFlags.cmake), the
# targets link -fsanitize=fuzzer. Seeds and fixed crash reproducers live in corpus/<target>/.
#
# CTest cases per target, label "fuzz": fuzz.<target>.regressions runs the target once on every
# file of its corpus (a fixed crash that comes back, `regression-*`, fails deterministically);
# fuzz.<target> fuzzes for SPSARL_FUZZ_SECONDS on a copy of the corpus in the build tree (the
# source tree's corpus is never written).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPSARL_FUZZ=ON needs clang (libFuzzer); use `cmake --preset fuzz` (clang-14, "
                      "Debian packages clang-14 libfuzzer-14-dev libclang-rt-14-dev)")
endif()
set(SPSARL_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz CTest case fuzzes for")

# toml++ from Debian is a shared library, so its parser would be neither instrumented for
# coverage nor checked by ASan. The config target gets its own copy of the config layer with
# toml++ compiled in (header-only mode), from the same sources as spsarl::config.
file(GLOB fuzz_config_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/config/*.cpp)
add_library(spsarl_fuzz_config STATIC ${fuzz_config_sources})
get_target_property(toml_includes tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
target_include_directories(spsarl_fuzz_config SYSTEM PRIVATE ${toml_includes})
target_compile_definitions(spsarl_fuzz_config PRIVATE TOML_HEADER_ONLY=1)
target_link_libraries(spsarl_fuzz_config PUBLIC spsarl::policy PRIVATE fmt::fmt spsarl_flags)
target_include_directories(spsarl_fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/src)

set(fuzz_dir ${CMAKE_CURRENT_SOURCE_DIR})
# spsarl_add_fuzzer(name [UNFIXABLE_IN lib] LIBS libraries...): UNFIXABLE_IN names a library
# whose own crashes on corrupt input we cannot fix (libhdf5): the fuzz case then ignores crashes
# whose innermost frame is in it and fails on any other, and known-crashes/<name>/ holds such
# inputs, replayed by <name>.known to show they still crash there and nowhere else.
function(spsarl_add_fuzzer name)
  cmake_parse_arguments(ARG "" "UNFIXABLE_IN" "LIBS" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} spsarl_flags)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  set(run ${fuzz_dir}/run_fuzzer.sh)
  add_test(NAME fuzz.${name}.regressions
           COMMAND ${run} regressions $<TARGET_FILE:${name}> ${fuzz_dir}/corpus/${name} ${work}/regressions 0)
  add_test(NAME fuzz.${name}
           COMMAND ${run} fuzz $<TARGET_FILE:${name}> ${fuzz_dir}/corpus/${name} ${work}/fuzz
                   ${SPSARL_FUZZ_SECONDS} ${ARG_UNFIXABLE_IN})
  math(EXPR timeout "${SPSARL_FUZZ_SECONDS} + 120")
  set_tests_properties(fuzz.${name}.regressions PROPERTIES LABELS "fuzz" TIMEOUT 120)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS "fuzz" TIMEOUT ${timeout} DEPENDS fuzz.${name}.regressions)
  if(ARG_UNFIXABLE_IN)
    add_test(NAME fuzz.${name}.known
             COMMAND ${run} known $<TARGET_FILE:${name}> ${fuzz_dir}/known-crashes/${name} ${work}/known 0
                     ${ARG_UNFIXABLE_IN})
    set_tests_properties(fuzz.${name}.known PROPERTIES LABELS "fuzz" TIMEOUT 120)
  endif()
endfunction()

spsarl_add_fuzzer(fuzz_config LIBS spsarl_fuzz_config)
spsarl_add_fuzzer(fuzz_checkpoint LIBS spsarl::checkpoint fmt::fmt)
spsarl_add_fuzzer(fuzz_gym_csv LIBS spsarl::check)
spsarl_add_fuzzer(fuzz_run_log UNFIXABLE_IN libhdf5 LIBS spsarl::runlog)
