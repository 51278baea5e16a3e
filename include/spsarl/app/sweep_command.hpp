// `spsarl sweep`: many runs (configs × variants × seeds) in one launch. Under MPI the ranks split
// into groups of --group-size consecutive ranks; a group that is free takes the next run (a shared
// counter, dist::RunDispenser) and trains it exactly as `spsarl train` would alone, so each
// result is bit-identical to it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace spsarl::dist {
class Communicator;
}

namespace spsarl::app {

struct SweepOptions {
  std::vector<std::filesystem::path> configs;
  std::vector<std::string> variants;   ///< empty: each config's own variant
  std::string seeds = "0";             ///< "0-9" or "0,3,5"
  std::vector<std::string> sets;
  std::filesystem::path out_dir;
  int group_size = 1;
  bool overwrite = false;
  bool resume = false;  ///< continue runs that have a checkpoint (completed runs are always skipped)
  bool quiet = false;
};

/// One run of a sweep, in sweep order.
struct SweepRun {
  std::filesystem::path config;
  std::string variant;  ///< empty: the config's own
  std::uint64_t seed = 0;
  std::filesystem::path out;
};

/// Parses "0-9" or "0,3,5" (throws std::invalid_argument).
std::vector<std::uint64_t> parse_seeds(const std::string& text);
/// The runs of a sweep, in order: configs, then variants, then seeds.
std::vector<SweepRun> plan_sweep(const SweepOptions& options);

int run_sweep(const SweepOptions& options, dist::Communicator* world);

}  // namespace spsarl::app
