// `spsarl sweep`: many runs (configs × variants × seeds) in one launch. Under MPI the ranks split
// into groups of --group-size consecutive ranks; a group that is free takes the next run (a shared
// counter, dist::RunDispenser) and trains it exactly as `spsarl train` would alone, so each
// result is bit-identical to it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "spsarl/run/options.hpp"
#include "spsarl/run/run_session.hpp"

namespace spsarl::dist {
class Communicator;
}

namespace spsarl::run {

/// One run of a sweep, in sweep order.
struct SweepRun {
  std::filesystem::path config;
  std::string variant;  ///< empty: the config's own
  std::uint64_t seed = 0;
  std::filesystem::path out;
};

/// The most runs one sweep may plan (configs x variants x seeds), checked before the plan is built.
inline constexpr std::uint64_t kMaxSweepRuns = 100000;

/// Parses "0-9" or "0,3,5": seeds 0 .. kMaxSeed, at most kMaxSweepRuns of them, none twice
/// (throws std::invalid_argument naming --seeds and the value).
std::vector<std::uint64_t> parse_seeds(const std::string& text);
/// The runs of a sweep, in order: configs, then variants, then seeds.
std::vector<SweepRun> plan_sweep(const SweepOptions& options);
/// Every problem of the plan found before any run starts, each once: contradicting options, every
/// config with its overrides and each variant, and every output path. Empty: the plan is good.
std::vector<std::string> check_sweep(const SweepOptions& options, const std::vector<SweepRun>& runs);

/// What a sweep decides about one run before its group trains it.
enum class RunPlan : std::uint64_t {
  kRun = 0,
  kSkip = 1,      ///< its log is a completed run of exactly this config: not run again
  kResume = 2,    ///< --resume and its checkpoint exists: continue from it
  kRestart = 3,   ///< --resume, a log of this run but no checkpoint yet: start it afresh
  kConflict = 4,  ///< a log of something else is in the way (without --overwrite)
  kStop = 5,      ///< SIGINT/SIGTERM arrived: launch nothing more
  kDiverged = 6,  ///< its log is a diverged run of exactly this config: reported, not run again
};

/// What a sweep has to say (on group roots), for the command to print; each run's own
/// messages arrive through the TrainReporter part.
class SweepReporter : public TrainReporter {
 public:
  /// The sweep could not start (root only).
  virtual void sweep_error(const std::string& message) { (void)message; }
  /// Something the sweep accepted but the user should know (root only).
  virtual void sweep_warning(const std::string& message) { (void)message; }
  /// Run `index` (0-based) of `total` was planned as `plan` (`why` explains a conflict).
  virtual void planned(std::int64_t index, std::size_t total, const SweepRun& run, RunPlan plan,
                       const std::string& why) {
    (void)index, (void)total, (void)run, (void)plan, (void)why;
  }
  /// Run `index` was trained and exited with `exit_code`.
  virtual void trained(std::int64_t index, std::size_t total, const SweepRun& run, int exit_code) {
    (void)index, (void)total, (void)run, (void)exit_code;
  }
};

/// Runs the sweep; returns the worst exit code of any run on any rank. `reporter` hears from
/// group roots only.
int sweep(const SweepOptions& options, dist::Communicator* world, SweepReporter& reporter);

}  // namespace spsarl::run
