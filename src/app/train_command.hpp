// `spsarl train` and `spsarl sweep` as commands: they call the run layer (spsarl/run) and print
// what it reports: progress, resume notices, warnings, errors and the final lines.
#pragma once

#include "spsarl/run/options.hpp"

namespace spsarl::dist {
class Communicator;
}

namespace spsarl::app {

/// Runs `spsarl train`. With `comm` (an MPI launch) every rank calls it; rank 0 writes the log.
int run_train(const run::TrainOptions& options, dist::Communicator* comm = nullptr);

/// Runs `spsarl sweep`; under MPI every rank of `world` calls it.
int run_sweep(const run::SweepOptions& options, dist::Communicator* world);

}  // namespace spsarl::app
