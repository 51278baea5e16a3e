// The whole `spsarl` command line (train, sweep, gym-check, config-keys and any other command
// of the `spsarl` executable) as one call, so that a program can add its own environments and
// still offer every command, MPI launches, logs and resume (CMake target `spsarl::cli`):
//
//   #include "spsarl/app/cli.hpp"
//   #include "spsarl/env/registry.hpp"
//   int main(int argc, char** argv) {
//     spsarl::env::register_env<MyEnv>(MyEnv::spec());
//     return spsarl::app::run_cli(argc, argv);
//   }
//
// See experiments/custom_env/ for a complete project and docs/guide.md, "Your own environment".
#pragma once

namespace spsarl::app {

/// Runs the command line `argv` (argv[0] is the program) exactly as the `spsarl` executable does
/// and returns its exit code (docs/guide.md, "Exit codes": 0 done, 1 bad input or I/O, 2 usage, 3 diverged,
/// 130 interrupted). Under mpirun/srun it initialises and finalises MPI itself. Call it once per
/// process, after every register_env, and return its value from main. A failed command may end
/// the process from inside (std::_Exit after a failed run, MPI_Abort on a failing rank).
int run_cli(int argc, char** argv);

}  // namespace spsarl::app
