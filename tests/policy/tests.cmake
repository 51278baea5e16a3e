# The AVX2 kernel clones of the ESN give the same bits as the baseline-ISA build.
add_executable(esn_digest ${CMAKE_CURRENT_SOURCE_DIR}/policy/esn_digest.cpp)
target_link_libraries(esn_digest PRIVATE spsarl::policy spsarl_flags)
add_executable(esn_digest_baseline_isa ${CMAKE_CURRENT_SOURCE_DIR}/policy/esn_digest.cpp
                                       ${PROJECT_SOURCE_DIR}/src/policy/esn.cpp)
target_include_directories(esn_digest_baseline_isa PRIVATE ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(esn_digest_baseline_isa PRIVATE SPSARL_NO_KERNEL_CLONES)
target_link_libraries(esn_digest_baseline_isa PRIVATE Eigen3::Eigen Random123::Random123 spsarl_spectra spsarl_flags)
# The same GCC 12 -Wuse-after-free false positive from Spectra that src/CMakeLists.txt silences
# for esn.cpp: a source property is per directory, so this second compile of the file needs its own.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_GREATER_EQUAL 12)
  target_compile_options(esn_digest_baseline_isa PRIVATE -Wno-use-after-free)
endif()
add_test(NAME policy.kernel_clones_agree
         COMMAND sh -c "a=$($<TARGET_FILE:esn_digest>) && b=$($<TARGET_FILE:esn_digest_baseline_isa>) && echo \"clones $a baseline $b\" && [ \"$a\" = \"$b\" ]")
set_tests_properties(policy.kernel_clones_agree PROPERTIES LABELS policy)
# The same for the gru, lstm and mlp kernels; the baseline build compiles them without
# -fno-trapping-math (a source property of src/), so GCC leaves their selects unvectorised there:
# the digest then also compares AVX2 code with scalar code.
add_executable(kernel_digest ${CMAKE_CURRENT_SOURCE_DIR}/policy/kernel_digest.cpp)
target_include_directories(kernel_digest PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kernel_digest PRIVATE spsarl::policy spsarl_flags)
add_executable(kernel_digest_baseline_isa ${CMAKE_CURRENT_SOURCE_DIR}/policy/kernel_digest.cpp
                                          ${PROJECT_SOURCE_DIR}/src/policy/gate_kernels.cpp
                                          ${PROJECT_SOURCE_DIR}/src/policy/ordered_gemv.cpp)
target_include_directories(kernel_digest_baseline_isa PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/include)
target_compile_definitions(kernel_digest_baseline_isa PRIVATE SPSARL_NO_KERNEL_CLONES)
target_link_libraries(kernel_digest_baseline_isa PRIVATE Random123::Random123 spsarl_flags)
add_test(NAME policy.gate_kernel_clones_agree
         COMMAND sh -c "a=$($<TARGET_FILE:kernel_digest>) && b=$($<TARGET_FILE:kernel_digest_baseline_isa>) && echo \"clones $a baseline $b\" && [ \"$a\" = \"$b\" ]")
set_tests_properties(policy.gate_kernel_clones_agree PROPERTIES LABELS policy)
# Every policy type under the trainer: its logged blocks, rank-count independence (serial and
# np 1-3) and kill -9 + resume, bit for bit (about 35 s: label long).
file(GLOB policy_type_configs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/policy/configs/*.toml)
add_test(NAME policy.types_ranks_and_resume
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/policy/policy_types.sh $<TARGET_FILE:spsarl> ${MPIEXEC_EXECUTABLE}
                 ${CMAKE_CURRENT_BINARY_DIR}/policy-types-work ${policy_type_configs})
set_tests_properties(policy.types_ranks_and_resume PROPERTIES LABELS "policy;mpi;long" ENVIRONMENT "${SPSARL_MPI_ENV}"
                     TIMEOUT 600)
