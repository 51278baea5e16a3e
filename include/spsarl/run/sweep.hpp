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

/// One value of each --grid axis: (key, value as given), in --grid order.
using GridPoint = std::vector<std::pair<std::string, std::string>>;

/// One run of a sweep, in sweep order. plan_sweep fills the first four; check_sweep, which loads
/// each config, the rest.
struct SweepRun {
  std::filesystem::path config;
  std::string variant;  ///< empty: the config's own
  GridPoint grid;       ///< empty without --grid
  std::uint64_t seed = 0;
  std::string name;         ///< the run name, `<run.name>-<variant|method>[-<grid tag>]-seed<k>`
  std::string config_hash;  ///< of the config with every override of this run
  std::filesystem::path out;  ///< `<out-dir>/<name>.h5`: the log's file stem is the run name
  std::int64_t iterations = 0;  ///< run.iterations of its config (for the progress display)
};

/// One --grid axis: a config key and its values, in the order given.
struct GridAxis {
  std::string key;
  std::vector<std::string> values;
};

/// The most runs one sweep may plan (configs x variants x grid points x seeds), checked before
/// the plan is built.
inline constexpr std::uint64_t kMaxSweepRuns = 100000;

/// Parses the --grid options ("section.key=v1,v2,..."; commas inside [...] or quotes do not
/// split). Refuses a malformed option, an empty list or value, a key given twice, a value listed
/// twice, a key also given by --set, run.seed (use --seeds) and spsa.variant with --variants
/// (std::invalid_argument naming --grid). Whether key and values are valid config settings is
/// check_sweep's job (the key table of src/config/keys.cpp, as for --set).
std::vector<GridAxis> parse_grids(const SweepOptions& options);
/// The run-name part of one grid point: encode_grid_item("key=value") of each axis, joined with
/// '-'. Injective, and only letters, digits, '.' and '_' appear in an item (see docs/guide.md,
/// "Log names").
std::string grid_tag(const GridPoint& point);
/// "key=value" with '_' -> "__", '=' -> "_e", '-' -> "_m", '+' -> "_p", and any other byte
/// outside [A-Za-z0-9.] -> "_xHH" (lower-case hex).
std::string encode_grid_item(const std::string& key, const std::string& value);

/// Parses "0-9" or "0,3,5": seeds 0 .. kMaxSeed, at most kMaxSweepRuns of them, none twice
/// (throws std::invalid_argument naming --seeds and the value).
std::vector<std::uint64_t> parse_seeds(const std::string& text);
/// The runs of a sweep, in order: configs, then variants, then grid points (the last --grid
/// varying fastest), then seeds. Names, hashes and paths are left to check_sweep.
std::vector<SweepRun> plan_sweep(const SweepOptions& options);
/// Every problem of the plan found before any run starts, each once: contradicting options, every
/// config with its overrides, each variant and grid value, two runs of one name, and every output
/// path. Fills each run's name, config hash and log path. Empty: the plan is good.
std::vector<std::string> check_sweep(const SweepOptions& options, std::vector<SweepRun>& runs);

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

/// One run a rank group is training, as the sweep root sees it.
struct RunningRun {
  std::size_t index = 0;        ///< in sweep order
  std::int64_t iteration = 0;   ///< iterations done (the run's next iteration)
  std::int64_t started_at = 0;  ///< the iteration this session started it at (a resume: > 0)
  std::int64_t started_ms = 0;  ///< when it started (system clock, ms since the epoch: ranks may be on other nodes)
};

/// The whole sweep at one moment, on the sweep root. Runs are handed out in sweep order, so the
/// runs not yet started are exactly the indices from `finished + running.size()` on.
struct SweepProgress {
  std::size_t finished = 0;             ///< runs done: trained, skipped, refused or failed
  std::int64_t trained_iterations = 0;  ///< iterations this sweep trained in its finished runs
  std::vector<RunningRun> running;      ///< in group order
  std::size_t groups = 1;               ///< rank groups training runs (1: serial)
};

/// Where the sweep root reads SweepProgress (under MPI: every group's slots of an MPI window).
class SweepProgressSource {
 public:
  virtual ~SweepProgressSource() = default;
  [[nodiscard]] virtual SweepProgress read() = 0;
};

/// One row of the table a sweep ends with: what its log says now.
struct SweepSummaryRow {
  std::string name;
  std::string status;           ///< the log's status; "no log" if there is none, "unreadable"
  std::int64_t iterations = 0;  ///< iterations logged
  std::int64_t planned_iterations = 0;
  double final_eval = 0;     ///< eval_return of the last iteration (NaN: none)
  double mean_last_100 = 0;  ///< mean finite eval_return of the last 100 iterations (NaN: none)
};

/// Reads every run's log (read only) for the final table, in sweep order.
std::vector<SweepSummaryRow> summarize_sweep(const std::vector<SweepRun>& runs);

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
  /// Sweep root only: the plan is accepted and the runs are about to start.
  virtual void sweep_started(const std::vector<SweepRun>& runs) { (void)runs; }
  /// Sweep root only, often (each iteration of its own group's run, between runs, and about ten
  /// times a second while it waits for the other groups): `source` reads every group's
  /// progress, so call it only when about to print.
  virtual void sweep_tick(SweepProgressSource& source) { (void)source; }
  /// Sweep root only, once every group has finished: the runs of the sweep, in order.
  virtual void sweep_finished(const std::vector<SweepRun>& runs) { (void)runs; }
};

/// Runs the sweep; returns the worst exit code of any run on any rank. `reporter` hears from
/// group roots only.
int sweep(const SweepOptions& options, dist::Communicator* world, SweepReporter& reporter);

}  // namespace spsarl::run
