// Steps of a sweep shared by its plan and its loop (private to src/run).
#pragma once

#include <string>
#include <vector>

#include "spsarl/run/sweep.hpp"

namespace spsarl::run::detail {

/// The `spsarl train` options of one run of the sweep (quiet: the sweep prints one line a run).
TrainOptions train_options(const SweepOptions& o, const SweepRun& r);

/// The group root's decision about one run; `why` explains a conflict.
RunPlan plan_run(const SweepOptions& o, const TrainOptions& t, std::string& why);

}  // namespace spsarl::run::detail
