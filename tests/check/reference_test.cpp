// Replays the Gymnasium reference trajectories of tests/data/gym-reference (bit-exact parity)
// and checks that the parity checker rejects malformed files with file, line and column.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>

#include "spsarl/check/reference_check.hpp"

namespace spsarl::check {
namespace {

const std::filesystem::path kData = std::filesystem::path(SPSARL_TEST_DATA_DIR) / "gym-reference";

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const std::string& l : lines) s += l + "\n";
  return s;
}

TEST(GymReference, EveryEnvironmentIsBitExact) {
  const DirectoryReport report = check_directory(kData);
  ASSERT_TRUE(report.errors.empty()) << joined(report.errors);
  ASSERT_EQ(report.files.size(), 5u);
  for (const FileReport& f : report.files) {
    SCOPED_TRACE(f.file);
    EXPECT_EQ(f.env_source, "episodes.csv");
    EXPECT_TRUE(f.passed()) << joined(f.messages);
    EXPECT_TRUE(f.bit_exact) << "one-step " << f.max_one_step_diff << " whole "
                             << f.max_whole_episode_diff_all;
    EXPECT_EQ(f.max_one_step_diff, 0.0);
    EXPECT_EQ(f.max_whole_episode_diff, 0.0);
    EXPECT_GT(f.episodes, 0);
    EXPECT_GT(f.whole_episodes_checked, 0);
  }
  EXPECT_TRUE(report.ok());
}

/// Copies the reference directory into a scratch one, with `file` replaced by `edit(lines)`.
template <class Edit>
std::filesystem::path broken_copy(const std::string& tag, const std::string& file, Edit edit,
                                  bool keep_index = true) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("spsarl-gym-" + tag);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ifstream in(kData / file);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  edit(lines);
  std::ofstream(dir / file) << joined(lines);
  if (keep_index) std::filesystem::copy_file(kData / "episodes.csv", dir / "episodes.csv");
  return dir;
}

std::string replace_field(const std::string& line, int column, const std::string& value) {
  std::vector<std::string> fields;
  std::stringstream ss(line);
  for (std::string f; std::getline(ss, f, ',');) fields.push_back(f);
  fields[static_cast<std::size_t>(column)] = value;
  std::string out;
  for (std::size_t i = 0; i < fields.size(); ++i) out += (i ? "," : "") + fields[i];
  return out;
}

TEST(GymReference, NonNumericFieldNamesFileLineAndColumn) {
  const auto dir = broken_copy("nonnumeric", "cartpole.csv", [](std::vector<std::string>& l) {
    l[5] = replace_field(l[5], 8, "abc");
  });
  const DirectoryReport report = check_directory(dir);
  EXPECT_FALSE(report.ok());
  ASSERT_EQ(report.errors.size(), 1u) << joined(report.errors);
  EXPECT_NE(report.errors[0].find("cartpole.csv:6, column 9 (state_2)"), std::string::npos)
      << report.errors[0];
  EXPECT_NE(report.errors[0].find("not a number"), std::string::npos);
}

TEST(GymReference, WrongColumnCountAndMissingHeader) {
  const auto cols =
      broken_copy("columns", "pendulum.csv", [](std::vector<std::string>& l) { l[3] += ",1.0"; });
  DirectoryReport report = check_directory(cols);
  ASSERT_EQ(report.errors.size(), 1u) << joined(report.errors);
  EXPECT_NE(report.errors[0].find("pendulum.csv:4: expected 11 columns, found 12"),
            std::string::npos)
      << report.errors[0];

  const auto header = broken_copy("header", "pendulum.csv",
                                  [](std::vector<std::string>& l) { l.erase(l.begin()); });
  report = check_directory(header);
  ASSERT_EQ(report.errors.size(), 1u) << joined(report.errors);
  EXPECT_NE(report.errors[0].find("pendulum.csv:1: missing header"), std::string::npos)
      << report.errors[0];
}

TEST(GymReference, RowsOutOfOrder) {
  const auto dir = broken_copy("order", "mountain_car.csv",
                               [](std::vector<std::string>& l) { std::swap(l[10], l[11]); });
  const DirectoryReport report = check_directory(dir);
  ASSERT_EQ(report.errors.size(), 1u) << joined(report.errors);
  EXPECT_NE(report.errors[0].find("mountain_car.csv:11, column 2 (t): rows out of order"),
            std::string::npos)
      << report.errors[0];
}

TEST(GymReference, ChangedValueIsAMismatch) {
  // A reward off by far more than 1e-12 on line 3 (the t = 2 row of episode 0).
  const auto dir =
      broken_copy("value", "mountain_car_continuous.csv",
                  [](std::vector<std::string>& l) { l[2] = replace_field(l[2], 3, "-0.5"); });
  const DirectoryReport report = check_directory(dir);
  EXPECT_TRUE(report.errors.empty()) << joined(report.errors);
  ASSERT_EQ(report.files.size(), 1u);
  EXPECT_FALSE(report.files[0].passed());
  EXPECT_FALSE(report.ok());
  ASSERT_FALSE(report.files[0].messages.empty());
  EXPECT_NE(report.files[0].messages[0].find("mountain_car_continuous.csv:3: one-step reward"),
            std::string::npos)
      << report.files[0].messages[0];
}

TEST(GymReference, EnvironmentFromColumnsWithoutIndex) {
  // An unrecognised file name and no episodes.csv: the columns decide, and every episode gets
  // the whole-episode check (MountainCar is insensitive, so that still passes).
  const auto dir = broken_copy(
      "columns-only", "mountain_car_continuous.csv", [](std::vector<std::string>&) {}, false);
  std::filesystem::rename(dir / "mountain_car_continuous.csv", dir / "recording.csv");
  const DirectoryReport report = check_directory(dir);
  ASSERT_TRUE(report.errors.empty()) << joined(report.errors);
  ASSERT_EQ(report.files.size(), 1u);
  EXPECT_EQ(report.files[0].env_id, "MountainCarContinuous-v0");
  EXPECT_EQ(report.files[0].env_source, "columns");
  EXPECT_EQ(report.files[0].whole_episodes_checked, report.files[0].episodes);
  EXPECT_TRUE(report.ok());
}

TEST(GymReference, MissingDirectoryFails) {
  const DirectoryReport report = check_directory(kData / "does-not-exist");
  EXPECT_FALSE(report.ok());
  ASSERT_EQ(report.errors.size(), 1u);
}

}  // namespace
}  // namespace spsarl::check
