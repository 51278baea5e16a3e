// The Gymnasium parity checker: replays reference trajectory CSVs (the format of
// tests/data/README.md) through the C++ environments, one step at a time from each recorded
// state and as whole episodes from the recorded t = 0 state. `spsarl gym-check` prints its
// report; the env tests call it directly.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace spsarl::check {

/// The tolerances of the reference data's README.
struct Tolerances {
  double one_step_abs = 1e-12;      ///< state and reward, one step from the recorded state
  long one_step_obs_ulps = 1;       ///< observations compared as float32
  double whole_episode_abs = 1e-6;  ///< state, observation and reward over a whole episode
  /// Whole-episode checks apply only to episodes whose episodes.csv entry has
  /// alt_same_length = 1 and alt_max_state_dev <= this.
  double max_alt_state_dev = 1e-8;
};

/// The result for one trajectory file.
struct FileReport {
  std::string file;        ///< file name within the directory
  std::string env_id;      ///< the environment it was replayed with
  std::string env_source;  ///< how env_id was chosen: "episodes.csv", "file name", "columns"
  int episodes = 0;
  int steps = 0;  ///< rows with t >= 1
  int whole_episodes_checked = 0;
  double max_one_step_diff = 0.0;           ///< largest |difference| over state, obs and reward
  double max_whole_episode_diff = 0.0;      ///< over the episodes with the whole-episode check
  double max_whole_episode_diff_all = 0.0;  ///< over every episode (informational)
  /// Every one-step and whole-episode replay (of every episode) reproduced every value and
  /// flag exactly.
  bool bit_exact = true;
  long mismatch_count = 0;            ///< values outside the tolerances
  std::vector<std::string> messages;  ///< the first mismatches, "file:line: ..."
  [[nodiscard]] bool passed() const noexcept { return mismatch_count == 0; }
};

struct DirectoryReport {
  std::vector<FileReport> files;    ///< the files that parsed, sorted by name
  std::vector<std::string> errors;  ///< malformed files and directory problems, "file:line: ..."
  /// Accepted but worth saying: e.g. an index row naming a file that is not in the directory (a
  /// partial copy of the reference set is legitimate, so its episodes are just not checked).
  std::vector<std::string> warnings;
  [[nodiscard]] bool ok() const noexcept {
    if (!errors.empty() || files.empty()) return false;
    for (const FileReport& f : files) {
      if (!f.passed()) return false;
    }
    return true;
  }
};

/// Checks every `*.csv` trajectory file in `dir` (episodes.csv is read as the index). The
/// environment of a file is, in order of preference: its env_id in episodes.csv, its file name
/// (acrobot.csv, mountain_car.csv, mountain_car_continuous.csv, cartpole.csv, pendulum.csv, or
/// a Gymnasium id such as CartPole-v1.csv), or its state/observation column counts (4/6
/// Acrobot, 4/4 CartPole, 2/3 Pendulum, 2/2 MountainCar if every action is 0, 1 or 2, else
/// MountainCarContinuous). Never throws for bad data: problems are reported in `errors`.
[[nodiscard]] DirectoryReport check_directory(const std::filesystem::path& dir,
                                              const Tolerances& tolerances = {});

}  // namespace spsarl::check
