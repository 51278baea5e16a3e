# One GoogleTest executable per layer, each linked against that layer only, so a core test
# cannot depend on MPI or HDF5 by accident. A folder may add CTest entries of its own (command
# line checks, mpiexec runs) in a `tests.cmake` beside its sources.
include(GoogleTest)

set(SPSARL_TEST_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

# Run MPI tests as root only when we are root (CI): OpenMPI refuses root without these.
set(SPSARL_MPI_ENV "")
execute_process(COMMAND id -u OUTPUT_VARIABLE SPSARL_UID OUTPUT_STRIP_TRAILING_WHITESPACE)
if(SPSARL_UID STREQUAL "0")
  set(SPSARL_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endif()
set(SPSARL_MPIEXEC ${MPIEXEC_EXECUTABLE} --oversubscribe)

# The cases of a script that dispatches on `case "$case" in`: its labels `  name)`, in order,
# into OUT. Editing the script re-runs the configuration, so a new case becomes a CTest entry.
function(spsarl_script_cases script out)
  file(STRINGS ${script} lines REGEX "^  [a-z0-9_]+\\)")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${script})
  set(cases "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^  ([a-z0-9_]+)\\).*" "\\1" case "${line}")
    list(APPEND cases ${case})
  endforeach()
  set(${out} ${cases} PARENT_SCOPE)
endfunction()

function(spsarl_add_test_dir dir)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp")
  if(sources)
    add_executable(test_${dir} ${sources})
    target_link_libraries(test_${dir} PRIVATE ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main spsarl_flags)
    # Tests may reach a layer's private headers ("dist/item_schedule.hpp"), as its sources do.
    target_include_directories(test_${dir} PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_compile_definitions(test_${dir} PRIVATE
      SPSARL_TEST_DATA_DIR="${SPSARL_TEST_DATA_DIR}"
      SPSARL_BINARY="$<TARGET_FILE:spsarl>")
    gtest_discover_tests(test_${dir} PROPERTIES LABELS ${dir} DISCOVERY_TIMEOUT 60)
  endif()
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${dir}/tests.cmake")
    include("${CMAKE_CURRENT_SOURCE_DIR}/${dir}/tests.cmake")
  endif()
endfunction()

spsarl_add_test_dir(rng spsarl::rng)
spsarl_add_test_dir(env spsarl::policy)  # some env tests run episodes with a policy
spsarl_add_test_dir(check spsarl::check)
spsarl_add_test_dir(policy spsarl::policy)
# The allocation tests' counting operator new (its own translation unit; counting_new.hpp says why).
target_sources(test_env PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/counting_new.cpp)
target_sources(test_policy PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/counting_new.cpp)
if(TARGET spsarl_mujoco)
  spsarl_add_test_dir(mujoco spsarl::mujoco)
  target_sources(test_mujoco PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/counting_new.cpp)
endif()
spsarl_add_test_dir(optim spsarl::optim)
spsarl_add_test_dir(config spsarl::config)
spsarl_add_test_dir(train spsarl::train)
target_sources(test_train PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support/counting_new.cpp)
spsarl_add_test_dir(baselines spsarl::run)
spsarl_add_test_dir(io spsarl::runlog spsarl::checkpoint)
spsarl_add_test_dir(dist spsarl::dist)
spsarl_add_test_dir(run spsarl::run)
# The analysis scripts' unittest files, one CTest case each (analysis.test_grid, ...), so that
# `ctest -j2` runs them side by side and a failure names its file.
file(GLOB analysis_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/analysis/test_*.py")
foreach(file IN LISTS analysis_tests)
  get_filename_component(stem ${file} NAME_WE)
  add_test(NAME analysis.${stem}
           COMMAND /usr/bin/python3 -m unittest discover -s ${CMAKE_CURRENT_SOURCE_DIR}/analysis -p ${stem}.py)
  set_tests_properties(analysis.${stem} PROPERTIES LABELS "analysis" TIMEOUT 300)
endforeach()
spsarl_add_test_dir(app spsarl::app)
spsarl_add_test_dir(package)
spsarl_add_test_dir(python)

# `ctest -j2` (the test presets) runs two cases at once. A case that starts MPI ranks claims both
# slots, so it never shares the 2-core machine with another case: its ranks already fill it, and
# the timing-sensitive ones (a rank killed mid-run, a signal at a given iteration) keep the pace
# they were written for.
get_directory_property(spsarl_script_tests TESTS)
foreach(t IN LISTS spsarl_script_tests)
  get_test_property(${t} LABELS t_labels)
  if("mpi" IN_LIST t_labels)
    set_tests_properties(${t} PROPERTIES PROCESSORS 2)
  endif()
endforeach()
