# MPI properties, run through mpiexec (label "mpi"). As root, OpenMPI needs SPSARL_MPI_ENV.
set(dist_dir ${CMAKE_CURRENT_SOURCE_DIR}/dist)
set(dist_work ${CMAKE_CURRENT_BINARY_DIR}/dist-work)
add_test(NAME mpi.rank_count_independence
         COMMAND ${dist_dir}/rank_independence.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/ranks ${dist_dir}/configs/cartpole_softmax.toml ${dist_dir}/configs/mcc_gaussian.toml
                 ${dist_dir}/configs/cartpole_q.toml)
# The plateau-escape rule (experiments/METHOD.md#plateau-escape) keeps θ rank-count independent.
add_test(NAME mpi.plateau_escape_rank_independence
         COMMAND ${dist_dir}/plateau_escape.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/plateau ${dist_dir}/configs/mountaincar_plateau.toml)
set_tests_properties(mpi.plateau_escape_rank_independence PROPERTIES LABELS "mpi" ENVIRONMENT "${SPSARL_MPI_ENV}" TIMEOUT 300)
add_test(NAME mpi.sweep_equivalence
         COMMAND ${dist_dir}/sweep_equivalence.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/sweep ${dist_dir}/configs/cartpole_softmax.toml ${dist_dir}/configs/mcc_gaussian.toml
                 ${dist_dir}/configs/cartpole_q.toml)
foreach(mode throw kill)
  add_test(NAME mpi.no_hang_when_a_rank_${mode}s
           COMMAND ${dist_dir}/no_hang.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                   ${dist_work}/fail-${mode} ${dist_dir}/configs/cartpole_softmax.toml ${mode})
endforeach()
# The dynamic schedule (run.mpi_schedule = "dynamic"): bit-identity at 1, 2, 3 and 16 ranks,
# deterministic wire figures, a schedule change on resume; and a failing rank under it, rank 0
# being the one that holds the shared episode counter.
add_test(NAME mpi.dynamic_schedule
         COMMAND ${dist_dir}/dynamic_schedule.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/dynamic ${dist_dir}/configs/cartpole_softmax.toml ${dist_dir}/configs/mcc_gaussian.toml)
foreach(fail throw:1 kill:1 kill:0 throw:0)
  string(REPLACE ":" ";" fail_parts ${fail})
  list(GET fail_parts 0 mode)
  list(GET fail_parts 1 rank)
  add_test(NAME mpi.no_hang_dynamic_when_rank_${rank}_${mode}s
           COMMAND ${dist_dir}/no_hang.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                   ${dist_work}/fail-dynamic-${mode}-${rank} ${dist_dir}/configs/cartpole_softmax.toml ${mode} ${rank}
                   --set run.mpi_schedule=dynamic)
  list(APPEND dynamic_fail_tests mpi.no_hang_dynamic_when_rank_${rank}_${mode}s)
endforeach()
set_tests_properties(mpi.rank_count_independence mpi.sweep_equivalence mpi.no_hang_when_a_rank_throws
                     mpi.no_hang_when_a_rank_kills mpi.dynamic_schedule ${dynamic_fail_tests}
                     PROPERTIES LABELS "mpi" ENVIRONMENT "${SPSARL_MPI_ENV}" TIMEOUT 600)
add_test(NAME mpi.replica_check_names_the_rank
         COMMAND ${dist_dir}/replica_check.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/replica ${dist_dir}/configs/cartpole_softmax.toml)
set_tests_properties(mpi.replica_check_names_the_rank PROPERTIES LABELS "mpi" ENVIRONMENT "${SPSARL_MPI_ENV}" TIMEOUT 120)
add_test(NAME mpi.sweep_interrupt_and_resume
         COMMAND ${dist_dir}/sweep_resume.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/sweep-resume ${dist_dir}/configs/acrobot_long.toml)
set_tests_properties(mpi.sweep_interrupt_and_resume PROPERTIES LABELS "mpi" ENVIRONMENT "${SPSARL_MPI_ENV}" TIMEOUT 300)
add_test(NAME mpi.sweep_and_checkpoint_safety
         COMMAND ${dist_dir}/sweep_safety.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/sweep-safety ${dist_dir}/configs/cartpole_softmax.toml)
set_tests_properties(mpi.sweep_and_checkpoint_safety PROPERTIES LABELS "mpi" ENVIRONMENT "${SPSARL_MPI_ENV}" TIMEOUT 120)
add_test(NAME mpi.sixteen_ranks_and_large_reservoirs
         COMMAND ${dist_dir}/many_ranks.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/many-ranks ${dist_dir}/configs/cartpole_softmax.toml
                 ${dist_dir}/configs/large_reservoir_dense.toml ${dist_dir}/configs/large_reservoir_sparse.toml)
set_tests_properties(mpi.sixteen_ranks_and_large_reservoirs PROPERTIES LABELS "mpi" ENVIRONMENT "${SPSARL_MPI_ENV}" TIMEOUT 300)
# Two simulated hosts (network + UTS namespaces, a veth pair, TCP between the daemons); skipped
# (exit 77) where namespaces cannot be made, e.g. without root.
add_test(NAME mpi.two_hosts
         COMMAND ${dist_dir}/two_hosts.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/two-hosts ${dist_dir}/configs/cartpole_softmax.toml)
set_tests_properties(mpi.two_hosts PROPERTIES LABELS "mpi" ENVIRONMENT "${SPSARL_MPI_ENV}" TIMEOUT 300
                     SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
# Grid sweeps, the naming rule, the sweep manifest and the SLURM batch script (issue 12).
add_test(NAME mpi.sweep_grid
         COMMAND ${dist_dir}/sweep_grid.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE} ${dist_work}/sweep-grid
                 ${dist_dir}/configs/cartpole_softmax.toml)
add_test(NAME mpi.sweep_manifest
         COMMAND ${dist_dir}/sweep_manifest.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE} ${dist_work}/sweep-manifest
                 ${dist_dir}/configs/acrobot_long.toml)
add_test(NAME mpi.slurm_sbatch_resume
         COMMAND ${dist_dir}/slurm_sweep.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE} ${dist_work}/slurm
                 ${PROJECT_SOURCE_DIR}/experiments/slurm/sweep.sbatch ${dist_dir}/configs/acrobot_long.toml)
set_tests_properties(mpi.sweep_grid mpi.sweep_manifest mpi.slurm_sbatch_resume
                     PROPERTIES LABELS "mpi;sweep" ENVIRONMENT "${SPSARL_MPI_ENV}" TIMEOUT 600)
# The same script on a real one-node SLURM started by the case (root, slurm-wlm and munge; else
# skipped with exit 77): scontrol requeue and the --signal time-limit warning, both resumed
# bit-identically. docs/cluster.md#a-real-slurm-cluster-in-a-test.
add_test(NAME mpi.slurm_real_cluster
         COMMAND ${dist_dir}/slurm_real.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE} ${dist_work}/slurm-real
                 ${PROJECT_SOURCE_DIR}/experiments/slurm/sweep.sbatch ${dist_dir}/configs/acrobot_long.toml)
set_tests_properties(mpi.slurm_real_cluster PROPERTIES LABELS "mpi;sweep;long" ENVIRONMENT "${SPSARL_MPI_ENV}"
                     TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
add_test(NAME sweep.naming_rule
         COMMAND ${dist_dir}/sweep_naming.sh $<TARGET_FILE:spsarl> ${dist_work}/sweep-naming
                 ${dist_dir}/configs/cartpole_softmax.toml ${dist_dir}/configs/cartpole_q.toml)
set_tests_properties(sweep.naming_rule PROPERTIES LABELS "sweep" TIMEOUT 300)

# Cases over about 5 s: label `long` (tests/app/tests.cmake says why). Rank-count independence
# keeps a fast case in the README's test command: mpi.rank_count_independence_quick.
add_test(NAME mpi.rank_count_independence_quick
         COMMAND ${dist_dir}/rank_independence.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${dist_work}/ranks-quick ${dist_dir}/configs/cartpole_softmax.toml)
set_tests_properties(mpi.rank_count_independence_quick PROPERTIES LABELS "mpi" ENVIRONMENT "${SPSARL_MPI_ENV}" TIMEOUT 300)
set_property(TEST mpi.rank_count_independence
                  mpi.dynamic_schedule mpi.sweep_interrupt_and_resume mpi.sixteen_ranks_and_large_reservoirs
                  mpi.two_hosts mpi.sweep_manifest mpi.slurm_sbatch_resume
             APPEND PROPERTY LABELS long)
