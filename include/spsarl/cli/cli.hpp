// The whole `spsarl` command line (train, sweep, gym-check, check-env, config-keys and any other
// command of the `spsarl` executable) as one call, so that a program can add its own
// environments and still offer every command, MPI launches, logs and resume (CMake target
// `spsarl::cli`):
//
//   #include "spsarl/cli/cli.hpp"
//   #include "spsarl/env/registry.hpp"
//   int main(int argc, char** argv) {
//     return spsarl::cli::run_cli(argc, argv, [] { spsarl::env::register_env<MyEnv>(MyEnv::spec()); });
//   }
//
// Registering inside run_cli's `register_environments` makes a mistake there (a bad spec, an id
// registered twice) an error message and exit code 1, for every command including --help. The
// older form, register_env in main before run_cli(argc, argv), still works; an exception it
// throws is reported the same way (a terminate handler active until run_cli starts), instead of
// `terminate called` and a core dump.
//
// See experiments/custom_env/ for a complete project and docs/environments.md.
#pragma once

#include <functional>

namespace spsarl::cli {

/// Runs the command line `argv` (argv[0] is the program) exactly as the `spsarl` executable does
/// and returns its exit code (docs/guide.md, "Exit codes": 0 done, 1 bad input or I/O, 2 usage, 3 diverged,
/// 130 interrupted). Under mpirun/srun it initialises and finalises MPI itself. Call it once per
/// process, after every register_env, and return its value from main. A failed command may end
/// the process from inside (std::_Exit after a failed run, MPI_Abort on a failing rank).
int run_cli(int argc, char** argv);

/// run_cli after calling `register_environments` (the program's register_env calls): an
/// exception it throws is printed as `<program>: error: ...` and gives exit code 1, before any
/// argument is looked at.
int run_cli(int argc, char** argv, const std::function<void()>& register_environments);

}  // namespace spsarl::cli
