# Writes the build's identity (version, git commit, build type, compiler) into OUTPUT from
# TEMPLATE; runs at configure time and, as the target spsarl_build_info, at every build, so a
# commit made since configuring is what the binary reports. configure_file rewrites OUTPUT only
# when its text changes, so an unchanged commit recompiles nothing.
#
#   cmake -DSOURCE_DIR=... -DTEMPLATE=... -DOUTPUT=... -DSPSARL_VERSION=... -DBUILD_TYPE=...
#         -DCOMPILER=... [-DSPSARL_GIT_COMMIT=...] [-DGIT_EXECUTABLE=...] -P SpsarlBuildInfoScript.cmake
#
# The commit is "unknown" outside a git checkout (a source tarball), when git is missing or
# fails, and when SOURCE_DIR is only a directory inside some other repository (a tarball
# unpacked in a checkout must not report that checkout's commit). SPSARL_GIT_COMMIT, if set,
# is used as is (a packager who knows the commit).
foreach(var SOURCE_DIR TEMPLATE OUTPUT SPSARL_VERSION)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "SpsarlBuildInfoScript.cmake: ${var} is not set")
  endif()
endforeach()

set(SPSARL_GIT_DESCRIBE "unknown")
set(SPSARL_GIT_HASH "unknown")
if(SPSARL_GIT_COMMIT)
  set(SPSARL_GIT_DESCRIBE "${SPSARL_GIT_COMMIT}")
  set(SPSARL_GIT_HASH "${SPSARL_GIT_COMMIT}")
else()
  if(NOT GIT_EXECUTABLE)
    find_program(GIT_EXECUTABLE git)
  endif()
  if(GIT_EXECUTABLE AND EXISTS "${SOURCE_DIR}/.git")
    execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" rev-parse --show-toplevel
                    RESULT_VARIABLE rc OUTPUT_VARIABLE top OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    file(REAL_PATH "${SOURCE_DIR}" source_real)
    if(rc EQUAL 0 AND top)
      file(REAL_PATH "${top}" top_real)
    endif()
    if(rc EQUAL 0 AND top_real STREQUAL source_real)
      execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                      RESULT_VARIABLE rc_d OUTPUT_VARIABLE describe OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      execute_process(COMMAND "${GIT_EXECUTABLE}" -C "${SOURCE_DIR}" rev-parse HEAD
                      RESULT_VARIABLE rc_h OUTPUT_VARIABLE hash OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
      if(rc_d EQUAL 0 AND rc_h EQUAL 0 AND describe AND hash)
        set(SPSARL_GIT_DESCRIBE "${describe}")
        set(SPSARL_GIT_HASH "${hash}")
      endif()
    endif()
  endif()
endif()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE "unknown")
endif()
if(NOT COMPILER)
  set(COMPILER "unknown")
endif()
configure_file("${TEMPLATE}" "${OUTPUT}" @ONLY)
