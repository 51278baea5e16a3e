// The whole spsarl command line (train, sweep, ..., MPI, logs, resume) with one more
// environment: register it, then hand over to spsarl. Every MPI rank runs this same main.
#include "point_mass.hpp"
#include "spsarl/app/cli.hpp"
#include "spsarl/env/registry.hpp"

int main(int argc, char** argv) {
  spsarl::env::register_env<point_mass::PointMassNoVel>(point_mass::PointMassNoVel::spec());
  return spsarl::app::run_cli(argc, argv);
}
