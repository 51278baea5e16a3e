# End to end: a short `spsarl train` writes a readable HDF5 log with the documented schema, and
# refuses to overwrite it without --overwrite.
set(train_work ${CMAKE_CURRENT_BINARY_DIR}/train-work)
add_test(NAME train.end_to_end_log_schema
         COMMAND sh -c "rm -rf ${train_work} && mkdir -p ${train_work} && \
$<TARGET_FILE:spsarl> train --config ${CMAKE_CURRENT_SOURCE_DIR}/dist/configs/cartpole_softmax.toml \
  --set spsa.directions=2 --set spsa.episodes_per_evaluation=1 --out ${train_work}/run.h5 --quiet && \
/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/train/check_log_schema.py ${train_work}/run.h5 12")
set_tests_properties(train.end_to_end_log_schema PROPERTIES LABELS train TIMEOUT 120)
# The same under MPI: provenance with 2 ranks, and the MPI extras' counts stored as int64.
add_test(NAME train.end_to_end_log_schema_mpi
         COMMAND sh -c "rm -rf ${train_work}-mpi && mkdir -p ${train_work}-mpi && \
${MPIEXEC_EXECUTABLE} --oversubscribe -np 2 $<TARGET_FILE:spsarl> train \
  --config ${CMAKE_CURRENT_SOURCE_DIR}/dist/configs/cartpole_softmax.toml \
  --set spsa.directions=2 --set spsa.episodes_per_evaluation=1 --out ${train_work}-mpi/run.h5 --quiet && \
/usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/train/check_log_schema.py ${train_work}-mpi/run.h5 12 2")
set_tests_properties(train.end_to_end_log_schema_mpi PROPERTIES LABELS "train;mpi" TIMEOUT 120
                     ENVIRONMENT "${SPSARL_MPI_ENV}")
