# Google Benchmark micro-benchmarks: one program per *_bench.cpp, named bench_<file>.
file(GLOB bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp")
foreach(src IN LISTS bench_sources)
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "_bench$" "" name ${name})
  if(name STREQUAL "locomotion" AND NOT TARGET spsarl_mujoco)
    continue()  # the MuJoCo tasks' benchmark needs the mujoco layer
  endif()
  add_executable(bench_${name} ${src})
  target_link_libraries(bench_${name} PRIVATE spsarl::train benchmark::benchmark benchmark::benchmark_main spsarl_flags)
  if(name STREQUAL "locomotion")
    target_link_libraries(bench_${name} PRIVATE spsarl::mujoco)
  endif()
  set_target_properties(bench_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endforeach()

# scale.sh's per-configuration probe: a plain program (one JSON line), since it needs the run
# log and the checkpoint layers as well.
add_executable(scale_probe ${CMAKE_CURRENT_SOURCE_DIR}/scale_probe.cpp)
target_link_libraries(scale_probe PRIVATE spsarl::train spsarl::runlog spsarl::checkpoint spsarl_flags)
set_target_properties(scale_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
# The MPI collectives' latency for the scaling model (experiments/benchmarks/scaling_model.py).
add_executable(collective_latency ${CMAKE_CURRENT_SOURCE_DIR}/collective_latency.cpp)
target_link_libraries(collective_latency PRIVATE spsarl::dist spsarl_flags)
set_target_properties(collective_latency PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
