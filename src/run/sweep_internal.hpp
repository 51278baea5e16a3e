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

/// The sweep's root, once the plan is accepted: renames each log still named by the old rule
/// (`<config stem>[-<variant>]-seed<k>.h5`) that holds its planned run, and its checkpoints, to
/// `<run name>.h5`, unless a file of the new name exists. Returns "old -> new" for each; throws
/// std::runtime_error if a rename fails.
std::vector<std::string> migrate_legacy_logs(const SweepOptions& o, const std::vector<SweepRun>& runs);

}  // namespace spsarl::run::detail
