// `spsarl evaluate`: a trained policy from its run log (or every run of a sweep directory)
// rolled out for K fresh episodes, keyed by an evaluation seed S
// (experiments/METHOD.md#evaluating-a-trained-policy), optionally split over MPI ranks, with
// the result identical for any rank count. The run layer checks, runs and writes the optional
// evaluation file; the command prints.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "spsarl/io/evaluation_file.hpp"

namespace spsarl::dist {
class Communicator;
}

namespace spsarl::run {

struct EvaluateOptions {
  std::filesystem::path log;       ///< --log: a run log, or a directory of run logs (a sweep)
  std::optional<std::string> run;  ///< --run NAME: the run to evaluate (checked against the log)
  std::string theta = "final";     ///< --theta final | initial | best (theta_best, METHOD.md)
  std::int64_t episodes = 100;     ///< --episodes K (default 100)
  std::uint64_t seed = 0;          ///< --seed S (default 0)
  std::vector<std::string> sets;   ///< --set: only env.max_episode_steps=...
  std::string mode = "sample";     ///< --mode sample | mean
  std::filesystem::path out;       ///< --out EVAL.h5 (empty: none)
  bool trajectories = false;       ///< --trajectories (with --out)
  bool overwrite = false;          ///< --overwrite an earlier evaluation file
};

/// The largest K: a million episodes of a 2000-step Acrobot is already about an hour here.
inline constexpr std::int64_t kMaxEvaluationEpisodes = 1'000'000;
/// The most trajectory data --trajectories may hold (all runs, all fields, as float64).
inline constexpr std::uint64_t kMaxTrajectoryBytes = std::uint64_t{1} << 30;
/// The only keys --set may change: they change the episodes, never the policy.
inline constexpr const char* kEvaluateSetKeys[] = {"env.max_episode_steps"};

struct EvaluationResult {
  io::EvaluationInfo info;
  std::vector<io::EvaluatedRun> runs;  ///< one per log, in file-name order
  bool directory = false;              ///< --log named a directory (and no --run picked one run)
};

/// Checks everything (options, every log, θ, the output path) before running any episode, then
/// evaluates and (root) writes --out. Throws std::runtime_error with a message for the user on
/// bad input; nothing is written then. Collective under MPI: every rank calls it and gets the
/// full result.
EvaluationResult evaluate(const EvaluateOptions& options, dist::Communicator* comm = nullptr);

}  // namespace spsarl::run
