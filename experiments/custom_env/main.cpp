// The whole spsarl command line (train, sweep, check-env, ..., MPI, logs, resume) with one more
// environment: register it inside run_cli, then spsarl takes over. Every MPI rank runs this same
// main. Registering inside run_cli makes a mistake in the spec an error message and exit code 1
// rather than an uncaught exception.
#include "point_mass.hpp"
#include "spsarl/cli/cli.hpp"
#include "spsarl/env/registry.hpp"

int main(int argc, char** argv) {
  return spsarl::cli::run_cli(
      argc, argv, [] { spsarl::env::register_env<point_mass::PointMassNoVel>(point_mass::PointMassNoVel::spec()); });
}
