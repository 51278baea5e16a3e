// What a command asks of the run layer: the options of `spsarl train` and `spsarl sweep` as
// plain data (the CLI fills them from its arguments; a user's own main can fill them too), and
// the exit codes every command returns.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace spsarl::run {

struct TrainOptions {
  std::filesystem::path config;         ///< a TOML config, or a run log (HDF5) to run again
  std::optional<std::string> run;       ///< --run NAME: with a run log as --config, the run expected in it
  std::vector<std::string> sets;        ///< --set section.key=value, in order
  std::optional<std::string> variant;   ///< --variant (same as --set spsa.variant=...)
  std::optional<std::uint64_t> seed;    ///< --seed (same as --set run.seed=...)
  std::optional<std::string> method;    ///< --method (same as --set run.method=...)
  /// --tag: an extra part of the run name, `<run.name>-<variant>-<tag>-seed<k>` (a grid sweep
  /// sets it to the run's grid values); letters, digits, '_', '-' and '.' only.
  std::string tag;
  std::filesystem::path out;            ///< --out RUN.h5
  bool overwrite = false;
  bool quiet = false;
  /// --checkpoint PATH; empty: `<out>.ckpt` beside the log.
  std::filesystem::path checkpoint;
  /// --resume [CKPT]: continue the run from a checkpoint (`resume_from` empty: the default one).
  bool resume = false;
  std::filesystem::path resume_from;
  /// --force: resume even though the config differs from the checkpoint's (the run's identity,
  /// i.e. name, seed, method and variant, must still match).
  bool force = false;
  /// The command that started the run (run::command_line of argv), recorded in the log's
  /// provenance; empty when the options come from elsewhere (a user's own main).
  std::string command_line;
};

struct SweepOptions {
  std::vector<std::filesystem::path> configs;
  std::vector<std::string> variants;   ///< empty: each config's own variant
  std::string seeds = "0";             ///< "0-9" or "0,3,5"
  std::vector<std::string> sets;
  /// --grid section.key=v1,v2,...: one axis each, in order; the sweep runs their Cartesian product.
  std::vector<std::string> grids;
  std::filesystem::path out_dir;
  int group_size = 1;
  bool overwrite = false;
  bool resume = false;  ///< continue runs that have a checkpoint (completed runs are always skipped)
  /// --extend: add runs (more seeds) to the finished or interrupted sweep in out_dir, whose runs
  /// must all be in this plan; they are left as they are (a completed run is never run again).
  bool extend = false;
  bool quiet = false;
  std::string command_line;  ///< as TrainOptions::command_line, given to every run
};

/// Exit codes, documented in docs/guide.md ("Exit codes").
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;      ///< bad input, I/O failure
inline constexpr int kExitUsage = 2;      ///< command-line syntax (CLI11)
inline constexpr int kExitDiverged = 3;   ///< a NaN/inf return stopped the run; the log says where
inline constexpr int kExitInterrupted = 130;

/// The largest seed: run.seed is a TOML integer, which is signed 64-bit.
inline constexpr std::uint64_t kMaxSeed = 9223372036854775807ULL;

/// Parses one seed (0 .. kMaxSeed) given to `option`; throws std::invalid_argument naming the
/// option and the value.
std::uint64_t parse_seed(std::string_view option, std::string_view text);

/// The config overrides the options stand for: the --set list, then --variant, --seed and
/// --method as `spsa.variant`, `run.seed` and `run.method` assignments.
std::vector<std::string> config_overrides(const TrainOptions& options);
/// Where each of config_overrides() came from, for messages: "--set ...", "--seed 5", ...
std::vector<std::string> config_override_names(const TrainOptions& options);

/// Refuses options that contradict each other or would be ignored (--resume with --overwrite,
/// --force without --resume, --seed with --set run.seed, ...) and an --out or --checkpoint that
/// is the config file. Throws std::invalid_argument.
void check_train_options(const TrainOptions& options);

}  // namespace spsarl::run
