// The Gymnasium parity checker (see reference_check.hpp).
#include "spsarl/check/reference_check.hpp"

#include <algorithm>
#include <charconv>
#include <set>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "spsarl/env/env.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/env/spec.hpp"

namespace spsarl::check {
using env::ActionType;
using env::Env;
using env::make;
using env::builtin_ids;
using env::StepResult;
namespace {

// Gymnasium's reference trajectories are of the five built-in environments (at most 4 state and
// 6 observation values); fixed-size rows keep the reader simple and bound a hostile file's rows.
constexpr int kMaxStateDim = 8;
constexpr int kMaxObservationDim = 8;
constexpr std::size_t kMaxMessages = 20;
constexpr int kFixedColumns = 6;  // episode, t, action, reward, terminated, truncated

/// A format problem, with where it is. Thrown inside the parser, reported as an error.
struct FormatError {
  std::string message;
};

std::string where(const std::string& file, long line) { return file + ":" + std::to_string(line); }

std::string fmt_double(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::vector<std::string_view> split(std::string_view line) {
  std::vector<std::string_view> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    if (comma == std::string_view::npos) {
      fields.push_back(line.substr(start));
      return fields;
    }
    fields.push_back(line.substr(start, comma - start));
    start = comma + 1;
  }
}

/// strtod over the whole field (exact for %.17g output).
std::optional<double> parse_double(std::string_view field) {
  if (field.empty() || field.size() > 64) return std::nullopt;
  char buf[72];
  std::memcpy(buf, field.data(), field.size());
  buf[field.size()] = '\0';
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(buf, &end);
  if (end != buf + field.size() || buf[0] == ' ' || buf[0] == '\t') return std::nullopt;
  return v;
}

std::optional<long> parse_long(std::string_view field) {
  const std::optional<double> v = parse_double(field);
  if (!v || !std::isfinite(*v) || *v != std::floor(*v) || std::fabs(*v) > 1e15) {
    return std::nullopt;
  }
  return static_cast<long>(*v);
}

/// Reads the lines of a file, stripping a trailing '\r'.
std::vector<std::string> read_lines(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw FormatError{path.filename().string() + ": cannot open"};
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
  }
  return lines;
}

// ---------------------------------------------------------------------------------------------
// episodes.csv

struct EpisodeInfo {
  std::string env_id;
  std::optional<long> steps;
  std::optional<double> alt_max_state_dev;
  std::optional<long> alt_same_length;
  long line = 0;
};

/// file name -> episode -> info
using EpisodeIndex = std::map<std::string, std::map<long, EpisodeInfo>>;

EpisodeIndex read_episode_index(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const std::vector<std::string> lines = read_lines(path);
  if (lines.empty()) throw FormatError{where(name, 1) + ": empty file, expected a header"};
  const std::vector<std::string_view> header = split(lines[0]);
  auto column = [&](std::string_view col) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == col) return i;
    }
    return std::nullopt;
  };
  const auto file_col = column("file");
  const auto episode_col = column("episode");
  if (!file_col || !episode_col) {
    throw FormatError{where(name, 1) + ": missing header (need columns 'file' and 'episode')"};
  }
  const auto env_col = column("env_id");
  const auto steps_col = column("steps");
  const auto dev_col = column("alt_max_state_dev");
  const auto same_col = column("alt_same_length");
  EpisodeIndex index;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    const long line_no = static_cast<long>(li) + 1;
    if (lines[li].empty()) continue;
    const std::vector<std::string_view> f = split(lines[li]);
    if (f.size() != header.size()) {
      throw FormatError{where(name, line_no) + ": expected " + std::to_string(header.size()) +
                        " columns, found " + std::to_string(f.size())};
    }
    auto bad = [&](std::size_t col, const char* what) {
      return FormatError{where(name, line_no) + ", column " + std::to_string(col + 1) + " (" +
                         std::string(header[col]) + "): " + what + " '" + std::string(f[col]) +
                         "'"};
    };
    EpisodeInfo info;
    info.line = line_no;
    const std::optional<long> episode = parse_long(f[*episode_col]);
    if (!episode) throw bad(*episode_col, "not an integer");
    if (env_col) info.env_id = std::string(f[*env_col]);
    if (steps_col && !f[*steps_col].empty()) {
      info.steps = parse_long(f[*steps_col]);
      if (!info.steps) throw bad(*steps_col, "not an integer");
    }
    if (dev_col && !f[*dev_col].empty()) {
      info.alt_max_state_dev = parse_double(f[*dev_col]);
      if (!info.alt_max_state_dev) throw bad(*dev_col, "not a number");
    }
    if (same_col && !f[*same_col].empty()) {
      info.alt_same_length = parse_long(f[*same_col]);
      if (!info.alt_same_length) throw bad(*same_col, "not an integer");
    }
    index[std::string(f[*file_col])][*episode] = std::move(info);
  }
  return index;
}

// What read_episode_index does not look at: its seeds (reset_seed, action_rng_seed) must be
// whole numbers 0 .. 2^64-1, as Gymnasium's seeding accepts (an error), and a file it names that
// is not beside it is said once (a warning: a partial copy of the set is legitimate). Kept apart
// from the reader, which is format-only. Assumes the index parsed.
void check_index_rows(const std::filesystem::path& path, DirectoryReport& out) {
  const std::string name = path.filename().string();
  const std::vector<std::string> lines = read_lines(path);
  const std::vector<std::string_view> header = split(lines[0]);
  std::set<std::string> missing;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    if (lines[li].empty()) continue;
    const std::vector<std::string_view> f = split(lines[li]);
    for (std::size_t col = 0; col < header.size() && col < f.size(); ++col) {
      const std::string at = where(name, static_cast<long>(li) + 1) + ", column " + std::to_string(col + 1) + " (" +
                             std::string(header[col]) + "): ";
      std::error_code ec;
      const std::string file(f[col]);
      if (header[col] == "file" && !missing.contains(file) &&
          (file.empty() || file.find('/') != std::string::npos ||
           !std::filesystem::is_regular_file(path.parent_path() / file, ec))) {
        missing.insert(file);
        out.warnings.push_back(at + "names '" + file + "', which is not a file beside " + name +
                               "; its episodes are not checked");
      } else if ((header[col] == "reset_seed" || header[col] == "action_rng_seed") && !f[col].empty()) {
        std::uint64_t seed = 0;
        const auto [ptr, rc] = std::from_chars(f[col].data(), f[col].data() + f[col].size(), seed);
        if (rc != std::errc() || ptr != f[col].data() + f[col].size())
          out.errors.push_back(at + "'" + file + "' is not a seed (a whole number 0 .. 2^64-1)");
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// trajectory files

struct Row {
  long line = 0;
  long episode = 0;
  long t = 0;
  double action = 0.0;
  double reward = 0.0;
  bool terminated = false;
  bool truncated = false;
  std::array<double, kMaxStateDim> state{};
  std::array<double, kMaxObservationDim> obs{};
};

struct Trajectory {
  int state_dim = 0;
  int obs_dim = 0;
  std::vector<std::string> header;
  std::vector<Row> rows;
  /// Row ranges [begin, end) of each episode.
  std::vector<std::pair<std::size_t, std::size_t>> episodes;
};

// Reads the header line: the fixed columns, then state_0.. and obs_0.. .
void read_header(const std::string& name, const std::string& line, Trajectory& traj) {
  for (std::string_view h : split(line)) traj.header.emplace_back(h);
  static constexpr std::array<std::string_view, kFixedColumns> kFixed = {
      "episode", "t", "action", "reward", "terminated", "truncated"};
  for (int i = 0; i < kFixedColumns; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (traj.header.size() <= k || traj.header[k] != kFixed[k]) {
      throw FormatError{where(name, 1) + ": missing header: column " + std::to_string(i + 1) +
                        " must be '" + std::string(kFixed[k]) + "' (header is episode,t,action," +
                        "reward,terminated,truncated,state_0..,obs_0..)"};
    }
  }
  std::size_t col = kFixedColumns;
  while (col < traj.header.size() &&
         traj.header[col] == "state_" + std::to_string(traj.state_dim)) {
    ++traj.state_dim;
    ++col;
  }
  while (col < traj.header.size() && traj.header[col] == "obs_" + std::to_string(traj.obs_dim)) {
    ++traj.obs_dim;
    ++col;
  }
  if (col != traj.header.size()) {
    throw FormatError{where(name, 1) + ", column " + std::to_string(col + 1) +
                      ": unexpected header name '" + traj.header[col] + "'"};
  }
  if (traj.state_dim == 0 || traj.obs_dim == 0 || traj.state_dim > kMaxStateDim ||
      traj.obs_dim > kMaxObservationDim) {
    throw FormatError{where(name, 1) + ": header has " + std::to_string(traj.state_dim) +
                      " state and " + std::to_string(traj.obs_dim) + " obs columns"};
  }
}

// One data line being read, for messages that name its line, column and text.
struct Line {
  const std::string& name;
  long number;
  const std::vector<std::string>& header;
  std::vector<std::string_view> fields;
  [[nodiscard]] FormatError bad(std::size_t c, const std::string& what) const {
    return FormatError{where(name, number) + ", column " + std::to_string(c + 1) + " (" + header[c] +
                       "): " + what + " '" + std::string(fields[c]) + "'"};
  }
  [[nodiscard]] double real(std::size_t c) const {
    const std::optional<double> v = parse_double(fields[c]);
    if (!v) throw bad(c, "not a number");
    return *v;
  }
  [[nodiscard]] bool flag(std::size_t c) const {
    if (fields[c] == "0") return false;
    if (fields[c] == "1") return true;
    throw bad(c, "not a 0/1 flag");
  }
};

// Where a data line is: its episode and t (its order in the file is checked by the caller).
Row parse_position(const Line& l) {
  Row row;
  row.line = l.number;
  const std::optional<long> episode = parse_long(l.fields[0]);
  if (!episode) throw l.bad(0, "not an integer");
  const std::optional<long> t = parse_long(l.fields[1]);
  if (!t) throw l.bad(1, "not an integer");
  row.episode = *episode;
  row.t = *t;
  return row;
}

// The values of a data line whose position is known and in order.
void parse_values(const Line& l, const Trajectory& traj, Row& row) {
  if (row.t == 0) {
    // After reset: no action or reward, both flags 0.
    if (!l.fields[2].empty()) row.action = l.real(2);
    if (!l.fields[3].empty()) row.reward = l.real(3);
    if (l.flag(4) || l.flag(5)) throw l.bad(l.flag(4) ? 4 : 5, "a flag is 1 at t = 0:");
  } else {
    row.action = l.real(2);
    row.reward = l.real(3);
    row.terminated = l.flag(4);
    row.truncated = l.flag(5);
  }
  for (int i = 0; i < traj.state_dim; ++i)
    row.state[static_cast<std::size_t>(i)] = l.real(static_cast<std::size_t>(kFixedColumns + i));
  for (int i = 0; i < traj.obs_dim; ++i)
    row.obs[static_cast<std::size_t>(i)] = l.real(static_cast<std::size_t>(kFixedColumns + traj.state_dim + i));
}

Trajectory read_trajectory(const std::filesystem::path& path) {
  const std::string name = path.filename().string();
  const std::vector<std::string> lines = read_lines(path);
  if (lines.empty()) throw FormatError{where(name, 1) + ": empty file, expected a header"};
  Trajectory traj;
  read_header(name, lines[0], traj);
  bool previous_done = true;  // the first row must start an episode
  long expected_episode = 0;
  for (std::size_t li = 1; li < lines.size(); ++li) {
    const long line_no = static_cast<long>(li) + 1;
    if (lines[li].empty()) {
      if (li + 1 == lines.size()) break;  // a final newline-only line
      throw FormatError{where(name, line_no) + ": empty line"};
    }
    const Line l{name, line_no, traj.header, split(lines[li])};
    if (l.fields.size() != traj.header.size()) {
      throw FormatError{where(name, line_no) + ": expected " + std::to_string(traj.header.size()) +
                        " columns, found " + std::to_string(l.fields.size())};
    }
    Row row = parse_position(l);
    const bool new_episode = traj.rows.empty() || row.episode != traj.rows.back().episode;
    if (new_episode) {
      if (row.episode != expected_episode)
        throw l.bad(0, "rows out of order: expected episode " + std::to_string(expected_episode) + ", found");
      if (row.t != 0) throw l.bad(1, "rows out of order: an episode must start at t = 0, found");
      ++expected_episode;
    } else {
      if (previous_done) throw l.bad(1, "row after the end of its episode (a flag was 1 on the previous row):");
      if (row.t != traj.rows.back().t + 1)
        throw l.bad(1, "rows out of order: expected t = " + std::to_string(traj.rows.back().t + 1) + ", found");
    }
    parse_values(l, traj, row);
    previous_done = row.terminated || row.truncated;
    if (new_episode) {
      if (!traj.episodes.empty()) traj.episodes.back().second = traj.rows.size();
      traj.episodes.emplace_back(traj.rows.size(), traj.rows.size());
    }
    traj.rows.push_back(row);
  }
  if (!traj.episodes.empty()) traj.episodes.back().second = traj.rows.size();
  if (traj.rows.empty()) throw FormatError{where(name, 2) + ": no data rows"};
  return traj;
}

// ---------------------------------------------------------------------------------------------
// environment selection

std::optional<std::string> env_from_file_name(const std::string& stem) {
  static const std::array<std::pair<std::string_view, std::string_view>, 5> kNames = {{
      {"acrobot", "Acrobot-v1"},
      {"mountain_car", "MountainCar-v0"},
      {"mountain_car_continuous", "MountainCarContinuous-v0"},
      {"cartpole", "CartPole-v1"},
      {"pendulum", "Pendulum-v1"},
  }};
  for (const auto& [file, id] : kNames) {
    if (stem == file) return std::string(id);
  }
  for (std::string_view id : builtin_ids()) {
    if (stem == id) return std::string(id);
  }
  return std::nullopt;
}

// The built-in whose state and observation sizes the columns have (Gymnasium's references are of
// the built-ins, as the registry describes them). Two with the same sizes (MountainCar-v0 and
// MountainCarContinuous-v0) are told apart by the actions: the discrete one if every action after
// the first row of an episode is one of its actions, else the continuous one.
std::optional<std::string> env_from_columns(const Trajectory& traj) {
  std::vector<env::EnvSpec> fits;
  for (std::string_view id : builtin_ids()) {
    env::EnvSpec spec = env::spec_of(*make(id));
    if (spec.state_dim == traj.state_dim && spec.observation_dim() == traj.obs_dim) fits.push_back(std::move(spec));
  }
  if (fits.size() <= 1) return fits.empty() ? std::nullopt : std::optional<std::string>(fits.front().id);
  const auto actions_fit = [&](const env::EnvSpec& spec) {
    return std::all_of(traj.rows.begin(), traj.rows.end(), [&](const Row& r) {
      return r.t == 0 ||
             (r.action >= 0.0 && r.action < static_cast<double>(spec.num_actions) && r.action == std::floor(r.action));
    });
  };
  for (const env::EnvSpec& spec : fits)
    if (spec.action_type() == ActionType::kDiscrete && actions_fit(spec)) return spec.id;
  for (const env::EnvSpec& spec : fits)
    if (spec.action_type() == ActionType::kContinuous) return spec.id;
  return fits.front().id;
}

// ---------------------------------------------------------------------------------------------
// replay

/// Distance in float32 ulps of two values that should be float32.
long f32_ulps(double a, double b) {
  const float fa = static_cast<float>(a);
  const float fb = static_cast<float>(b);
  if (fa == fb) return 0;
  if (std::isnan(fa) || std::isnan(fb)) return std::numeric_limits<long>::max();
  auto ordered = [](float x) {
    std::int32_t i;
    std::memcpy(&i, &x, sizeof i);
    return i < 0 ? static_cast<std::int64_t>(INT32_MIN) - i : static_cast<std::int64_t>(i);
  };
  return static_cast<long>(std::llabs(ordered(fa) - ordered(fb)));
}

double abs_diff(double a, double b) {
  if (a == b) return 0.0;  // also equal infinities
  const double d = std::fabs(a - b);
  return std::isnan(d) ? std::numeric_limits<double>::infinity() : d;
}

class Replayer {
 public:
  Replayer(FileReport& report, const Trajectory& traj, const Tolerances& tol)
      : report_(report), traj_(traj), tol_(tol) {}

  void mismatch(long line, const std::string& what) {
    ++report_.mismatch_count;
    if (report_.messages.size() < kMaxMessages) {
      report_.messages.push_back(where(report_.file, line) + ": " + what);
    }
  }

  /// Takes the recorded step `row` from the environment's current state; returns false if the
  /// step could not be taken (bad action), after reporting it.
  bool step(Env& env, const Row& row, StepResult& result) {
    try {
      if (env.action_type() == ActionType::kDiscrete) {
        if (row.action != std::floor(row.action) || std::fabs(row.action) > 1e9) {
          mismatch(row.line, "action " + fmt_double(row.action) + " is not an integer");
          return false;
        }
        result = env.step(static_cast<int>(row.action));
      } else {
        const std::array<double, 1> a = {row.action};
        result = env.step(a);
      }
    } catch (const std::exception& e) {
      mismatch(row.line, std::string("step threw: ") + e.what());
      return false;
    }
    return true;
  }

  /// Compares the environment with `row`; returns the largest absolute difference. `check`
  /// decides whether tolerance violations count (whole-episode replays of sensitive episodes
  /// are only measured).
  double compare(const Env& env, const Row& row, const StepResult* result, const char* kind,
                 double abs_tol, bool check, bool obs_in_ulps, bool& exact) {
    double worst = 0.0;
    const std::span<const double> s = env.state();
    const std::span<const double> o = env.observation();
    for (int i = 0; i < traj_.state_dim; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double d = abs_diff(s[k], row.state[k]);
      if (d != 0.0) exact = false;
      worst = std::max(worst, d);
      if (check && !(d <= abs_tol)) {
        mismatch(row.line, std::string(kind) + " state_" + std::to_string(i) + ": expected " +
                               fmt_double(row.state[k]) + ", got " + fmt_double(s[k]));
      }
    }
    for (int i = 0; i < traj_.obs_dim; ++i) {
      const auto k = static_cast<std::size_t>(i);
      const double d = abs_diff(o[k], row.obs[k]);
      if (d != 0.0) exact = false;
      worst = std::max(worst, d);
      const bool bad =
          obs_in_ulps ? f32_ulps(o[k], row.obs[k]) > tol_.one_step_obs_ulps : !(d <= abs_tol);
      if (check && bad) {
        mismatch(row.line, std::string(kind) + " obs_" + std::to_string(i) + ": expected " +
                               fmt_double(row.obs[k]) + ", got " + fmt_double(o[k]));
      }
    }
    if (result != nullptr) {
      const double d = abs_diff(result->reward, row.reward);
      if (d != 0.0) exact = false;
      worst = std::max(worst, d);
      if (check && !(d <= abs_tol)) {
        mismatch(row.line, std::string(kind) + " reward: expected " + fmt_double(row.reward) +
                               ", got " + fmt_double(result->reward));
      }
      if (result->terminated != row.terminated || result->truncated != row.truncated) {
        exact = false;
        if (check) {
          mismatch(row.line, std::string(kind) +
                                 " flags: expected terminated=" + std::to_string(row.terminated) +
                                 " truncated=" + std::to_string(row.truncated) +
                                 ", got terminated=" + std::to_string(result->terminated) +
                                 " truncated=" + std::to_string(result->truncated));
        }
      }
    }
    return worst;
  }

  void one_step(Env& env, std::size_t begin, std::size_t end) {
    const std::span<const double> s0(traj_.rows[begin].state.data(),
                                     static_cast<std::size_t>(traj_.state_dim));
    env.set_state(s0, 0);
    bool exact = true;
    double worst =
        compare(env, traj_.rows[begin], nullptr, "reset", tol_.one_step_abs, true, true, exact);
    for (std::size_t r = begin + 1; r < end; ++r) {
      const Row& prev = traj_.rows[r - 1];
      const Row& row = traj_.rows[r];
      env.set_state(
          std::span<const double>(prev.state.data(), static_cast<std::size_t>(traj_.state_dim)),
          static_cast<int>(prev.t));
      StepResult result;
      if (!step(env, row, result)) {
        exact = false;
        continue;
      }
      worst = std::max(
          worst, compare(env, row, &result, "one-step", tol_.one_step_abs, true, true, exact));
    }
    report_.max_one_step_diff = std::max(report_.max_one_step_diff, worst);
    if (!exact) report_.bit_exact = false;
  }

  void whole_episode(Env& env, std::size_t begin, std::size_t end, bool check) {
    env.set_state(std::span<const double>(traj_.rows[begin].state.data(),
                                          static_cast<std::size_t>(traj_.state_dim)),
                  0);
    bool exact = true;
    double worst = 0.0;
    bool done = false;
    for (std::size_t r = begin + 1; r < end; ++r) {
      const Row& row = traj_.rows[r];
      if (done) {
        exact = false;
        if (check) {
          mismatch(row.line, "whole-episode: the replay ended at t = " + std::to_string(row.t - 1) +
                                 ", the recording continues");
        }
        worst = std::numeric_limits<double>::infinity();
        break;
      }
      StepResult result;
      if (!step(env, row, result)) {
        exact = false;
        worst = std::numeric_limits<double>::infinity();
        break;
      }
      done = result.done();
      worst = std::max(worst, compare(env, row, &result, "whole-episode", tol_.whole_episode_abs,
                                      check, false, exact));
    }
    report_.max_whole_episode_diff_all = std::max(report_.max_whole_episode_diff_all, worst);
    if (check) {
      report_.max_whole_episode_diff = std::max(report_.max_whole_episode_diff, worst);
      ++report_.whole_episodes_checked;
    }
    if (!exact) report_.bit_exact = false;
  }

 private:
  FileReport& report_;
  const Trajectory& traj_;
  const Tolerances& tol_;
};

}  // namespace

namespace {

// Which environment a trajectory file records: episodes.csv, else its name, else its columns.
bool choose_env(const std::filesystem::path& path, const Trajectory& traj, const std::map<long, EpisodeInfo>* infos,
                FileReport& report, DirectoryReport& out) {
  const std::string name = path.filename().string();
  if (infos != nullptr && !infos->empty() && !infos->begin()->second.env_id.empty()) {
    report.env_id = infos->begin()->second.env_id;
    report.env_source = "episodes.csv";
  } else if (auto by_name = env_from_file_name(path.stem().string())) {
    report.env_id = *by_name;
    report.env_source = "file name";
  } else if (auto by_columns = env_from_columns(traj)) {
    report.env_id = *by_columns;
    report.env_source = "columns";
  } else {
    out.errors.push_back(where(name, 1) + ": cannot tell the environment (" + std::to_string(traj.state_dim) +
                         " state and " + std::to_string(traj.obs_dim) + " obs columns)");
    return false;
  }
  return true;
}

// Replays every episode of one trajectory file; problems go to `out`.
void check_file(const std::filesystem::path& path, const EpisodeIndex& index, const Tolerances& tolerances,
                DirectoryReport& out) {
  const std::string name = path.filename().string();
  Trajectory traj;
  try {
    traj = read_trajectory(path);
  } catch (const FormatError& e) {
    out.errors.push_back(e.message);
    return;
  }
  FileReport report;
  report.file = name;
  const auto indexed = index.find(name);
  const std::map<long, EpisodeInfo>* infos = indexed == index.end() ? nullptr : &indexed->second;
  if (!choose_env(path, traj, infos, report, out)) return;
  std::unique_ptr<Env> env;
  try {
    env = make(report.env_id);
  } catch (const std::invalid_argument& e) {
    out.errors.push_back(where(name, 1) + ": " + e.what());
    return;
  }
  if (static_cast<int>(env->state().size()) != traj.state_dim || env->observation_dim() != traj.obs_dim) {
    out.errors.push_back(where(name, 1) + ": " + report.env_id + " has " + std::to_string(env->state().size()) +
                         " state and " + std::to_string(env->observation_dim()) + " obs values, the file " +
                         std::to_string(traj.state_dim) + " and " + std::to_string(traj.obs_dim));
    return;
  }
  Replayer replay(report, traj, tolerances);
  for (const auto& [begin, end] : traj.episodes) {
    const Row& first = traj.rows[begin];
    const EpisodeInfo* info = nullptr;
    if (infos != nullptr) {
      const auto it = infos->find(first.episode);
      if (it != infos->end()) info = &it->second;
    }
    if (info != nullptr && info->steps && *info->steps != static_cast<long>(end - begin - 1))
      out.errors.push_back(where("episodes.csv", info->line) + ": " + name + " episode " +
                           std::to_string(first.episode) + " has " + std::to_string(end - begin - 1) +
                           " steps, the index says " + std::to_string(*info->steps));
    // Without an index entry every episode gets the whole-episode check.
    bool check_whole = true;
    if (info != nullptr && (info->alt_same_length || info->alt_max_state_dev)) {
      check_whole = info->alt_same_length.value_or(1) == 1 &&
                    info->alt_max_state_dev.value_or(0.0) <= tolerances.max_alt_state_dev;
    }
    ++report.episodes;
    report.steps += static_cast<int>(end - begin - 1);
    replay.one_step(*env, begin, end);
    replay.whole_episode(*env, begin, end, check_whole);
  }
  out.files.push_back(std::move(report));
}

}  // namespace

DirectoryReport check_directory(const std::filesystem::path& dir, const Tolerances& tolerances) {
  DirectoryReport out;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    out.errors.push_back(dir.string() + ": not a directory");
    return out;
  }
  std::vector<std::filesystem::path> files;
  std::optional<std::filesystem::path> index_path;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".csv") continue;
    if (entry.path().filename() == "episodes.csv") {
      index_path = entry.path();
    } else {
      files.push_back(entry.path());
    }
  }
  if (ec) out.errors.push_back(dir.string() + ": " + ec.message());
  std::sort(files.begin(), files.end());
  if (files.empty()) out.errors.push_back(dir.string() + ": no trajectory CSV files");
  EpisodeIndex index;
  if (index_path) {
    try {
      index = read_episode_index(*index_path);
      check_index_rows(*index_path, out);
    } catch (const FormatError& e) {
      out.errors.push_back(e.message);
    }
  }
  for (const std::filesystem::path& path : files) check_file(path, index, tolerances, out);
  return out;
}

}  // namespace spsarl::check
