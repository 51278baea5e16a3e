// The `spsarl` executable: the command line of spsarl::cli::run_cli with the built-in
// environments, and Gymnasium's MuJoCo locomotion tasks when spsarl was built with MuJoCo.
#include "spsarl/cli/cli.hpp"

#ifdef SPSARL_HAVE_MUJOCO
#include "spsarl/mujoco/locomotion.hpp"
#endif

int main(int argc, char** argv) {
#ifdef SPSARL_HAVE_MUJOCO
  return spsarl::cli::run_cli(argc, argv, spsarl::mujoco::register_locomotion_envs);
#else
  return spsarl::cli::run_cli(argc, argv);
#endif
}
