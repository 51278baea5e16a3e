// run_gym_check (the body of `spsarl gym-check`) on the reference data and a broken copy.
// Built as its own executable by tests.cmake because it needs the app layer.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "app/gym_check.hpp"

namespace spsarl::app {
namespace {

using ::testing::HasSubstr;

const std::filesystem::path kData(SPSARL_TEST_DATA_DIR);

TEST(RunGymCheck, ReferenceDataIsBitExact) {
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_EQ(run_gym_check(kData / "gym-reference", out, err), 0) << err.str();
  const std::string text = out.str();
  for (const char* id : {"Acrobot-v1", "MountainCar-v0", "MountainCarContinuous-v0", "CartPole-v1", "Pendulum-v1"}) {
    EXPECT_THAT(text, HasSubstr(id));
  }
  EXPECT_THAT(text, ::testing::Not(HasSubstr("bit-exact no")));
  EXPECT_THAT(text, HasSubstr("all environments match"));
  EXPECT_EQ(err.str(), "");
}

TEST(RunGymCheck, BrokenDataFailsNamingFileLineAndColumn) {
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_NE(run_gym_check(kData / "gym-broken-nonnumeric", out, err), 0);
  EXPECT_THAT(err.str(), HasSubstr("cartpole.csv:6, column 9 (state_2): not a number 'abc'"));
}

TEST(RunGymCheck, MissingDirectoryFails) {
  std::ostringstream out;
  std::ostringstream err;
  EXPECT_NE(run_gym_check(kData / "no-such-dir", out, err), 0);
  EXPECT_THAT(err.str(), HasSubstr("not a directory"));
}

}  // namespace
}  // namespace spsarl::app
