// The sweep loop: rank groups, dynamic run assignment, one plan per run, one exit code.
#include <fmt/format.h>

#include <algorithm>
#include <optional>

#include "spsarl/dist/mpi_session.hpp"
#include "spsarl/run/sweep.hpp"
#include "sweep_internal.hpp"

namespace spsarl::run {
namespace {

// The plan's effect on the run's options; false: nothing to train. Updates `worst`.
bool apply_plan(RunPlan plan, TrainOptions& t, int& worst) {
  switch (plan) {
    case RunPlan::kStop:
    case RunPlan::kSkip:
      return false;
    case RunPlan::kDiverged:
      worst = std::max(worst, kExitDiverged);
      return false;
    case RunPlan::kConflict:
      worst = std::max(worst, kExitError);
      return false;
    case RunPlan::kResume:
      t.resume = true;
      return true;
    case RunPlan::kRestart:
      t.overwrite = true;  // killed before its first checkpoint: nothing to resume from
      return true;
    case RunPlan::kRun:
      return true;
  }
  return false;
}

// Results never depend on the group size (keyed randomness), so a layout other than the one
// asked for is a warning, not an error: the sweep is still correct, only its parallelism differs.
void warn_about_groups(const SweepOptions& o, dist::Communicator* world, SweepReporter& reporter) {
  const int ranks = world == nullptr ? 1 : world->size();
  if (o.group_size <= 1 || world == nullptr || world->rank() != 0) {
    if (world == nullptr && o.group_size > 1)
      reporter.sweep_warning(fmt::format("--group-size {} has no effect without an MPI launch (mpirun -np N); the "
                                         "runs train one after another on 1 process",
                                         o.group_size));
    return;
  }
  if (o.group_size > ranks)
    reporter.sweep_warning(fmt::format("--group-size {} is larger than the {} ranks: every run trains on all {} ranks",
                                       o.group_size, ranks, ranks));
  else if (ranks % o.group_size != 0)
    reporter.sweep_warning(fmt::format("--group-size {} does not divide the {} ranks: the last group has {} rank(s)",
                                       o.group_size, ranks, ranks % o.group_size));
}

// The root checks the whole plan before any run starts, and every rank learns whether it may
// go on, so none waits for a root that gave up.
std::optional<std::vector<SweepRun>> plan_on_all_ranks(const SweepOptions& o, dist::Communicator* world,
                                                       SweepReporter& reporter) {
  const bool root = world == nullptr || world->rank() == 0;
  std::vector<SweepRun> runs;
  std::uint64_t ok = 1;
  try {
    runs = plan_sweep(o);
  } catch (const std::exception& e) {
    if (root) reporter.sweep_error(e.what());
    ok = 0;
  }
  if (ok == 1 && root) {
    const std::vector<std::string> problems = check_sweep(o, runs);
    for (const auto& m : problems) reporter.sweep_error(m);
    if (!problems.empty()) ok = 0;
  }
  if (ok == 1 && root) {
    try {
      std::filesystem::create_directories(o.out_dir);
    } catch (const std::exception& e) {
      reporter.sweep_error(e.what());
      ok = 0;
    }
  }
  if (world != nullptr) world->broadcast(&ok, sizeof ok, 0);
  if (ok == 0) return std::nullopt;
  warn_about_groups(o, world, reporter);
  return runs;
}

}  // namespace

int sweep(const SweepOptions& o, dist::Communicator* world, SweepReporter& reporter) {
  const std::optional<std::vector<SweepRun>> planned = plan_on_all_ranks(o, world, reporter);
  if (!planned) return kExitError;
  const std::vector<SweepRun>& runs = *planned;
  std::optional<dist::Communicator> group_comm;
  std::optional<dist::RunDispenser> dispenser;
  if (world != nullptr) {
    world->barrier();  // the output directory exists before any group writes to it
    group_comm.emplace(world->split_groups(std::min(o.group_size, world->size())));
    dispenser.emplace(*world);
  }
  const bool group_root = !group_comm || group_comm->rank() == 0;
  int worst = kExitOk;
  for (std::int64_t next = 0;;) {
    // Dynamic assignment: a group that finishes takes the next run. Each run's result does not
    // depend on which group trains it, only the order in which logs appear does.
    std::int64_t i = dispenser ? (group_root ? dispenser->next() : 0) : next++;
    if (group_comm) group_comm->broadcast(&i, sizeof i, 0);
    if (i >= static_cast<std::int64_t>(runs.size())) break;
    const SweepRun& r = runs[static_cast<std::size_t>(i)];
    TrainOptions t = detail::train_options(o, r);
    // The group root decides and tells its group, so no rank reads a file another is writing.
    std::string why;
    auto plan = static_cast<std::uint64_t>(group_root ? detail::plan_run(o, t, why) : RunPlan::kRun);
    if (group_comm) group_comm->broadcast(&plan, sizeof plan, 0);
    if (group_root) reporter.planned(i, runs.size(), r, static_cast<RunPlan>(plan), why);
    if (static_cast<RunPlan>(plan) == RunPlan::kStop) break;
    if (!apply_plan(static_cast<RunPlan>(plan), t, worst)) continue;
    // Every rank hears its own run's errors (a set-up error names the rank that found it).
    const int rc = train(t, group_comm ? &*group_comm : nullptr, reporter);
    if (group_root) reporter.trained(i, runs.size(), r, rc);
    worst = std::max(worst, rc);
    if (rc == kExitInterrupted) break;  // SIGINT/SIGTERM stops the sweep, not just one run
  }
  if (world != nullptr) {
    // One exit code for the whole job: the worst of any run on any rank.
    const auto all = world->allgather(static_cast<std::uint64_t>(worst));
    for (auto v : all) worst = std::max(worst, static_cast<int>(v));
  }
  return worst;
}

}  // namespace spsarl::run
