# Command-line checks of `spsarl train` (tests/app): exact resume after kill -9 / SIGTERM
# (label "resume") and one CTest entry per bad-input case (label "bad_input"). The case list
# is read from bad_input.sh itself (its `case` labels), so adding a case there adds a test.
set(app_dir ${CMAKE_CURRENT_SOURCE_DIR}/app)
set(app_work ${CMAKE_CURRENT_BINARY_DIR}/app-work)

foreach(mode serial mpi mpi_dynamic sigterm mpi_sigterm)
  add_test(NAME resume.${mode}
           COMMAND ${app_dir}/resume.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE} ${app_work}/resume-${mode}
                   ${app_dir}/configs/long.toml ${mode})
  set_tests_properties(resume.${mode} PROPERTIES LABELS "resume" TIMEOUT 300 ENVIRONMENT "${SPSARL_MPI_ENV}")
endforeach()
set_tests_properties(resume.mpi resume.mpi_dynamic resume.mpi_sigterm PROPERTIES LABELS "resume;mpi")
# The same with the plateau-escape state in the checkpoint (experiments/METHOD.md#plateau-escape).
foreach(mode serial mpi)
  add_test(NAME resume.plateau_escape_${mode}
           COMMAND ${app_dir}/resume.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE} ${app_work}/resume-plateau-${mode}
                   ${app_dir}/configs/plateau.toml ${mode})
  set_tests_properties(resume.plateau_escape_${mode} PROPERTIES LABELS "resume" TIMEOUT 300 ENVIRONMENT "${SPSARL_MPI_ENV}")
endforeach()
set_tests_properties(resume.plateau_escape_mpi PROPERTIES LABELS "resume;mpi")

spsarl_script_cases(${app_dir}/bad_input.sh bad_input_cases)
foreach(case IN LISTS bad_input_cases)
  add_test(NAME bad_input.${case}
           COMMAND ${app_dir}/bad_input.sh $<TARGET_FILE:spsarl> ${app_work}/bad-input/${case} ${case})
  # 77: the case needs something this machine does not allow (mounting a tmpfs as non-root).
  # SPSARL_MPIEXEC: the cases of a sweep under mpiexec (-np 2 or 3) use it.
  set_tests_properties(bad_input.${case} PROPERTIES LABELS "bad_input" TIMEOUT 60 SKIP_RETURN_CODE 77
                       ENVIRONMENT "${SPSARL_MPI_ENV};SPSARL_MPIEXEC=${MPIEXEC_EXECUTABLE}")
endforeach()

# The key table of docs/configuration.md is `spsarl config-keys`, verbatim.
add_test(NAME app.config_reference_in_docs
         COMMAND ${app_dir}/config_reference.sh $<TARGET_FILE:spsarl> ${PROJECT_SOURCE_DIR}/docs/configuration.md)
set_tests_properties(app.config_reference_in_docs PROPERTIES LABELS "app")

# A disk that fills up at any point of a run (needs root for a tmpfs; skipped otherwise).
add_test(NAME mishap.disk_full_at_any_point
         COMMAND ${app_dir}/disk_full.sh $<TARGET_FILE:spsarl> ${app_work}/disk_full ${app_dir}/configs/long.toml)
set_tests_properties(mishap.disk_full_at_any_point PROPERTIES LABELS "mishap" TIMEOUT 900 SKIP_RETURN_CODE 77)

# Mishaps (closed or full streams, logs open elsewhere, signals, resumes of finished runs): one
# CTest entry per `case` label of mishaps.sh.
spsarl_script_cases(${app_dir}/mishaps.sh mishap_cases)
foreach(case IN LISTS mishap_cases)
  add_test(NAME mishap.${case}
           COMMAND ${app_dir}/mishaps.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE} ${app_work}/mishap/${case} ${case})
  set_tests_properties(mishap.${case} PROPERTIES LABELS "mishap" TIMEOUT 180 SKIP_RETURN_CODE 77)
endforeach()
set_tests_properties(mishap.mpi_statistics_across_resume mishap.mpi_disk_full mishap.worker_signal
                     mishap.stuck_rank
                     PROPERTIES LABELS "mishap;mpi")

# A run re-created from its log (`spsarl train --config RUN.h5`) is bit-identical to the original
# (except wall_time and the session's provenance): serially, under MPI, and for a sweep's log.
foreach(mode serial mpi sweep)
  add_test(NAME recreate.${mode}
           COMMAND ${app_dir}/recreate.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE} ${app_work}/recreate-${mode} ${mode})
  set_tests_properties(recreate.${mode} PROPERTIES LABELS "recreate" TIMEOUT 300 ENVIRONMENT "${SPSARL_MPI_ENV}")
endforeach()
set_tests_properties(recreate.mpi PROPERTIES LABELS "recreate;mpi")

# `spsarl --version` and the git commit lookup of cmake/SpsarlBuildInfoScript.cmake.
add_test(NAME app.version_and_build_info
         COMMAND ${app_dir}/build_info.sh $<TARGET_FILE:spsarl> ${PROJECT_SOURCE_DIR} $<CONFIG> ${app_work}/build-info)
set_tests_properties(app.version_and_build_info PROPERTIES LABELS "app")

# `spsarl evaluate` (tests/app/evaluate.sh): one CTest entry per `case` label.
spsarl_script_cases(${app_dir}/evaluate.sh evaluate_cases)
foreach(case IN LISTS evaluate_cases)
  add_test(NAME evaluate.${case}
           COMMAND ${app_dir}/evaluate.sh $<TARGET_FILE:spsarl> ${app_work}/evaluate/${case} ${case})
  set_tests_properties(evaluate.${case} PROPERTIES LABELS "evaluate" TIMEOUT 180 SKIP_RETURN_CODE 77
                       ENVIRONMENT "${SPSARL_MPI_ENV};SPSARL_MPIEXEC=${MPIEXEC_EXECUTABLE}")
endforeach()
set_tests_properties(evaluate.rank_count_independence evaluate.theta_best_mpi evaluate.bad_out_disk_full_mpi
                     evaluate.bad_ranks_disagree_mpi PROPERTIES LABELS "evaluate;mpi")
# An 8-run grid sweep, its evaluation and both analysis scripts.
set_tests_properties(evaluate.sweep_grid_groups PROPERTIES LABELS "evaluate")

# The experiment scripts' shared option parsing and checks (experiments/lib/script.sh).
add_test(NAME app.experiment_script_options
         COMMAND ${app_dir}/experiment_scripts.sh ${PROJECT_SOURCE_DIR} ${app_work}/experiment-scripts)
set_tests_properties(app.experiment_script_options PROPERTIES LABELS "app" TIMEOUT 120)

# experiments/memory_tasks.sh on a tiny setting (label "quick": about 3 s of CPU; the timeout
# allows for a loaded machine).
add_test(NAME app.memory_tasks_smoke
         COMMAND ${app_dir}/memory_tasks_smoke.sh $<TARGET_FILE:spsarl> ${app_work}/memory-tasks)
set_tests_properties(app.memory_tasks_smoke PROPERTIES LABELS "app;quick" TIMEOUT 300 ENVIRONMENT "${SPSARL_MPI_ENV}")

# Errors from a user's environment code, through a user's executable built here (faster than
# tests/package/custom_env.sh, which builds against an installed package): Corridor-v0 with
# deliberate faults (tests/support/faulty_env.hpp), and experiments/custom_env's PointMassNoVel.
add_executable(test_corridor_cli ${app_dir}/faulty_env_main.cpp)
target_link_libraries(test_corridor_cli PRIVATE spsarl::cli spsarl_flags)
add_executable(test_point_mass_cli ${PROJECT_SOURCE_DIR}/experiments/custom_env/main.cpp)
target_link_libraries(test_point_mass_cli PRIVATE spsarl::cli spsarl_flags)
spsarl_script_cases(${app_dir}/env_errors.sh env_error_cases)
foreach(case IN LISTS env_error_cases)
  set(exe test_corridor_cli)
  if(case STREQUAL "point_mass_example")
    set(exe test_point_mass_cli)
  endif()
  add_test(NAME env_errors.${case}
           COMMAND ${app_dir}/env_errors.sh $<TARGET_FILE:${exe}> $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                   ${app_work}/env-errors/${case} ${case})
  set_tests_properties(env_errors.${case} PROPERTIES LABELS "app;env_errors" TIMEOUT 300 ENVIRONMENT "${SPSARL_MPI_ENV}")
endforeach()

# Cases over about 5 s on an idle 2-core machine: label `long`, left out of the README's test
# command and run by CI's long stage (.ci/run; docs/testing.md#labels). Fast cases of the same
# properties stay in the README's command: exact resume after a signal (mishap.signal_*), resume
# under MPI (mishap.mpi_statistics_across_resume, resume.plateau_escape_mpi).
set_property(TEST resume.serial resume.mpi resume.mpi_dynamic resume.sigterm resume.mpi_sigterm
                  resume.plateau_escape_serial mishap.disk_full_at_any_point
             APPEND PROPERTY LABELS long)

# Workflow: the sweep's progress and final table, extending a sweep, evaluate's defaults, CSV
# export, command-line errors: one CTest entry per `case` label of workflow.sh.
spsarl_script_cases(${app_dir}/workflow.sh workflow_cases)
foreach(case IN LISTS workflow_cases)
  add_test(NAME workflow.${case}
           COMMAND ${app_dir}/workflow.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE} ${app_work}/workflow/${case} ${case})
  set_tests_properties(workflow.${case} PROPERTIES LABELS "app" TIMEOUT 300 SKIP_RETURN_CODE 77)
endforeach()
set_tests_properties(workflow.sweep_extend_mpi PROPERTIES LABELS "app;mpi" ENVIRONMENT "${SPSARL_MPI_ENV}")
# Two runs of 2000 iterations each, so that a plain line every 10 s catches both groups running.
set_tests_properties(workflow.sweep_progress_mpi PROPERTIES LABELS "app;mpi;long" ENVIRONMENT "${SPSARL_MPI_ENV}"
                     TIMEOUT 600)
