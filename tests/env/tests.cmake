# Command-line checks of `spsarl gym-check` (included by tests/CMakeLists.txt for tests/env).
# The reference data must pass; each deliberately broken copy in tests/data/gym-broken-* must
# fail (exit code, WILL_FAIL) and name the file, line and column (PASS_REGULAR_EXPRESSION).

add_test(NAME env.gym_check.reference
         COMMAND $<TARGET_FILE:spsarl> gym-check ${SPSARL_TEST_DATA_DIR}/gym-reference)
set_tests_properties(env.gym_check.reference PROPERTIES LABELS env)

add_test(NAME env.gym_check.reference_bit_exact
         COMMAND $<TARGET_FILE:spsarl> gym-check ${SPSARL_TEST_DATA_DIR}/gym-reference)
set_tests_properties(env.gym_check.reference_bit_exact PROPERTIES LABELS env
  PASS_REGULAR_EXPRESSION "all environments match"
  FAIL_REGULAR_EXPRESSION "bit-exact no")

set(spsarl_env_broken
  "nonnumeric|cartpole\\.csv:6, column 9 \\(state_2\\): not a number 'abc'"
  "columns|pendulum\\.csv:4: expected 11 columns, found 12"
  "order|mountain_car\\.csv:11, column 2 \\(t\\): rows out of order")
foreach(entry IN LISTS spsarl_env_broken)
  string(FIND "${entry}" "|" bar)
  string(SUBSTRING "${entry}" 0 ${bar} kind)
  math(EXPR start "${bar} + 1")
  string(SUBSTRING "${entry}" ${start} -1 pattern)
  set(dir ${SPSARL_TEST_DATA_DIR}/gym-broken-${kind})
  add_test(NAME env.gym_check.broken_${kind}_fails
           COMMAND $<TARGET_FILE:spsarl> gym-check ${dir})
  set_tests_properties(env.gym_check.broken_${kind}_fails PROPERTIES LABELS env WILL_FAIL TRUE)
  add_test(NAME env.gym_check.broken_${kind}_message
           COMMAND $<TARGET_FILE:spsarl> gym-check ${dir})
  set_tests_properties(env.gym_check.broken_${kind}_message PROPERTIES LABELS env
    PASS_REGULAR_EXPRESSION "${pattern}")
endforeach()

# run_gym_check itself, without the CLI (links the app layer, unlike test_env).
add_executable(test_env_gym_check ${CMAKE_CURRENT_SOURCE_DIR}/env/gym_check_function.cpp)
target_link_libraries(test_env_gym_check PRIVATE spsarl::app GTest::gtest GTest::gmock
                      GTest::gtest_main spsarl_flags)
target_compile_definitions(test_env_gym_check PRIVATE
  SPSARL_TEST_DATA_DIR="${SPSARL_TEST_DATA_DIR}")
target_include_directories(test_env_gym_check PRIVATE ${PROJECT_SOURCE_DIR}/src)  # app/gym_check.hpp
gtest_discover_tests(test_env_gym_check PROPERTIES LABELS env DISCOVERY_TIMEOUT 60)
