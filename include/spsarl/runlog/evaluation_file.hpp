// The HDF5 file of `spsarl evaluate --out EVAL.h5`: per-episode returns and lengths of every
// evaluated run, optionally with its trajectories. Schema in experiments/analysis/LOG_SCHEMA.md
// ("Evaluation file"). HDF5 itself stays in src/runlog.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "spsarl/core/return_stats.hpp"

namespace spsarl::io {

/// The steps of every episode of one run, concatenated in episode order; episode i is rows
/// [offsets[i], offsets[i] + lengths[i]). Row-major: a field of width w has rows × w values.
struct EvaluationTrajectories {
  int agent_dim = 0, observation_dim = 0, state_dim = 0, action_dim = 0;
  std::vector<std::int64_t> offsets;
  std::vector<double> agent_inputs, observations, states, actions, rewards;
};

/// Which θ_best `--theta best` evaluated: the log's io::BestTheta without θ.
struct BestChoice {
  std::int64_t iteration = -1;  ///< k: θ_best is θ_{k+1}, evaluated by row k's eval_return
  double eval_return = 0.0;
  std::int64_t first_iteration = 0, next_iteration = 0;  ///< chosen among rows first .. next-1
};

/// One evaluated run.
struct EvaluatedRun {
  std::string run;  ///< the log's run name
  std::string log;  ///< the log's path, as given
  std::string method, head, env_id, config_hash, training_status;
  std::int64_t theta_iteration =
      0;  ///< θ_k evaluated: 0 for theta_initial, the rows for theta_final, k+1 for theta_best
  std::int64_t max_episode_steps = 0;  ///< the time limit in force
  std::optional<BestChoice> best;      ///< with --theta best
  std::vector<double> returns;
  std::vector<std::int64_t> lengths;
  ReturnStats stats;
  std::optional<EvaluationTrajectories> trajectories;
};

/// What describes the whole evaluation.
struct EvaluationInfo {
  std::string source;  ///< --log as given (a file or a directory)
  std::string theta;   ///< "final", "initial" or "best"
  std::string mode;    ///< "sample" or "mean"
  std::uint64_t seed = 0;
  std::int64_t episodes = 0;
  std::vector<std::string> sets;  ///< the --set assignments
};

/// Throws std::runtime_error naming `path` unless it could be written: its directory must exist;
/// an existing file is refused unless `overwrite`, and even then unless it is an evaluation file
/// (never a run log, a device or anything else) that no other process has open. Touches nothing.
void check_evaluation_output(const std::filesystem::path& path, bool overwrite);

/// Whether `path` is an HDF5 file with the evaluation file's schema marker (read only).
[[nodiscard]] bool is_evaluation_file(const std::filesystem::path& path);

/// Writes the file: built as `<path>.new.<pid>` and renamed into place only once complete
/// (without `overwrite`, never over a file that appeared meanwhile).
void write_evaluation_file(const std::filesystem::path& path, const EvaluationInfo& info,
                           const std::vector<EvaluatedRun>& runs, bool overwrite);

}  // namespace spsarl::io
