// A user's executable as docs/environments.md describes it, with the test environment
// Corridor-v0 (tests/support/faulty_env.hpp), for tests/app/env_errors.sh. The environment
// variable SPSARL_TEST_REGISTRATION picks a registration mistake: bad_spec or duplicate inside
// run_cli's registration function, old_bad_spec or old_duplicate in main before run_cli (the
// older form of cli.hpp).
#include <cstdlib>
#include <string>

#include "../support/faulty_env.hpp"
#include "spsarl/cli/cli.hpp"
#include "spsarl/env/registry.hpp"

namespace {

spsarl::env::EnvSpec bad_spec() {
  spsarl::env::EnvSpec s = spsarl::testing::Corridor::spec("BadSpec-v0");
  s.position_indices = {7};  // there are 2 components
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  using spsarl::testing::Corridor;
  const char* env_mode = std::getenv("SPSARL_TEST_REGISTRATION");
  const std::string mode = env_mode != nullptr ? env_mode : "";
  if (mode == "old_duplicate" || mode == "old_bad_spec") {
    spsarl::env::register_env<Corridor>(Corridor::spec());
    if (mode == "old_duplicate") spsarl::env::register_env<Corridor>(Corridor::spec());
    if (mode == "old_bad_spec") spsarl::env::register_env<Corridor>(bad_spec());
    return spsarl::cli::run_cli(argc, argv);
  }
  return spsarl::cli::run_cli(argc, argv, [&] {
    spsarl::env::register_env<Corridor>(Corridor::spec());
    if (mode == "duplicate") spsarl::env::register_env<Corridor>(Corridor::spec());
    if (mode == "bad_spec") spsarl::env::register_env<Corridor>(bad_spec());
  });
}
