# The Python package (label `python`; src/python, docs/python.md), when it was built (pybind11
# found). Each case runs one test file of tests/python with the build tree's package on
# PYTHONPATH, as /usr/bin/python3 with Debian's numpy, h5py, matplotlib and pandas.
#   python.logs       spsarl.load_run / load_runs: arrays, typed config, provenance, pandas, bad files
#   python.policy     spsarl.Policy acts as `spsarl evaluate --trajectories`, bit for bit
#   python.train      spsarl.train on a Python (numpy) MountainCar equals training on the C++ one;
#                     continuous actions; bad environments; Ctrl-C (KeyboardInterrupt, log interrupted)
#   python.train_mpi  the same under mpirun: the log is identical at 1 and 2 ranks (and serially)
#   python.plot       `python3 -m spsarl.plot` is experiments/analysis/learning_curves.py
#   python.install    `cmake --install --component python` into a prefix, imported from there
if(NOT TARGET spsarl_python)
  return()
endif()
set(python_dir ${CMAKE_CURRENT_SOURCE_DIR}/python)
set(python_env "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "SPSARL_BINARY=$<TARGET_FILE:spsarl>"
    "SPSARL_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "SPSARL_MPIEXEC=${MPIEXEC_EXECUTABLE}" ${SPSARL_MPI_ENV})
foreach(case logs policy plot)
  add_test(NAME python.${case} COMMAND /usr/bin/python3 ${python_dir}/test_${case}.py)
  set_tests_properties(python.${case} PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "${python_env}")
endforeach()
add_test(NAME python.train COMMAND /usr/bin/python3 ${python_dir}/test_train.py PythonEnvTest)
set_tests_properties(python.train PROPERTIES LABELS "python" TIMEOUT 300 ENVIRONMENT "${python_env}")
add_test(NAME python.train_mpi COMMAND /usr/bin/python3 ${python_dir}/test_train.py MpiTrainTest)
set_tests_properties(python.train_mpi PROPERTIES LABELS "python;mpi" TIMEOUT 600 ENVIRONMENT "${python_env}")
add_test(NAME python.install
         COMMAND bash ${python_dir}/install.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/python_install
                 $<TARGET_FILE:spsarl> ${PROJECT_SOURCE_DIR})
set_tests_properties(python.install PROPERTIES LABELS python TIMEOUT 300 ENVIRONMENT "${SPSARL_MPI_ENV}")
