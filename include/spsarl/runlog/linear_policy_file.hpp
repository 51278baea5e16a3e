// A linear policy in ARS's published convention, as an HDF5 file: `spsarl export-policy` writes
// one, `spsarl evaluate --linear-policy` replays one (docs/locomotion.md#external-linear-policies).
//
// | object | kind | type | meaning |
// |---|---|---|---|
// | `/W` | dataset [actions, observations] | float64 | a = W (o − obs_mean) / obs_std (+ b) |
// | `/b` | dataset [actions], optional | float64 | a bias (spsarl's linear policy has one; ARS's has none) |
// | `/obs_mean`, `/obs_std` | datasets [observations], optional | float64 | the standardisation (absent: 0 and 1) |
// | `/` @`clip_actions` | attribute, optional | int64 | 1: the action is clipped to the env's bounds (spsarl's deterministic head); absent or 0: passed as is (ARS) |
// | `/` @`env_id`, @`source` | attributes, optional | string | what it was trained on, where it came from |
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace spsarl::io {

struct LinearPolicyFile {
  Eigen::MatrixXd W;                ///< actions × observations
  std::optional<Eigen::VectorXd> b;  ///< actions
  std::optional<Eigen::VectorXd> obs_mean, obs_std;  ///< observations each
  bool clip_actions = false;
  std::string env_id;  ///< empty when the file does not say
  std::string source;  ///< e.g. the run log it was exported from
  /// The environment's settings in `--set` form (`env.params.NAME=VALUE`, `env.max_episode_steps=N`):
  /// those of the run it was exported from, which a replay applies before its own --set. Stored
  /// as the attribute `env_settings`, one per line, each env.max_episode_steps=N or
  /// env.params.NAME=VALUE (what --set may change in a replay).
  std::vector<std::string> env_settings;
};

/// Reads and checks FILE: W present, 2-D and finite; b, obs_mean and obs_std of matching sizes and
/// finite; obs_std > 0. Throws std::runtime_error naming the file and the problem.
LinearPolicyFile read_linear_policy(const std::filesystem::path& path);

/// Writes `policy` to `path`, which must not exist (never replaced); checked as read_linear_policy
/// would check it, before anything is written. Throws std::runtime_error.
void write_linear_policy(const std::filesystem::path& path, const LinearPolicyFile& policy);

}  // namespace spsarl::io
