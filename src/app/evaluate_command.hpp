// `spsarl evaluate` as a command: calls run::evaluate and prints its result as a table or, with
// --json, as exactly one JSON object on stdout.
#pragma once

#include "spsarl/run/evaluate.hpp"

namespace spsarl::dist {
class Communicator;
}

namespace spsarl::app {

/// Runs `spsarl evaluate`; under MPI every rank calls it and rank 0 prints. Returns the exit code.
int run_evaluate(const run::EvaluateOptions& options, bool json, dist::Communicator* comm = nullptr);

}  // namespace spsarl::app
