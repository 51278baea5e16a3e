// The return range a custom environment declares (EnvSpec::return_range) is recorded in its run
// log as the run attributes env_return_min and env_return_max; a built-in environment's log has
// neither (LOG_SCHEMA.md).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../env/wide_env.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/run/run_session.hpp"
#include "spsarl/runlog/run_log.hpp"

namespace spsarl::run {
namespace {

namespace fs = std::filesystem;

// A two-iteration run of `env_id`; returns the log's contents.
io::RunContents train_on(const fs::path& dir, const std::string& env_id) {
  const fs::path cfg = dir / (env_id + ".toml"), out = dir / (env_id + ".h5");
  std::ofstream(cfg) << "[run]\nname = \"ranged\"\niterations = 2\n[env]\nid = \"" << env_id
                     << "\"\nmax_episode_steps = 20\n[policy]\nhead = \"greedy\"\nreservoir_size = 8\n";
  TrainOptions o;
  o.config = cfg;
  o.out = out;
  o.quiet = true;
  TrainReporter quiet;
  EXPECT_EQ(train(o, nullptr, quiet), 0);
  return io::read_run(out);
}

TEST(ReturnRangeLog, RecordedForACustomEnvNotForABuiltIn) {
  const fs::path dir = fs::temp_directory_path() / ("spsarl_return_range_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  env::EnvSpec spec = env::testing::WideEnv::spec(false, "WideRangedLog-v0");
  spec.return_range = env::ReturnRange{-200.0, 0.5};
  env::register_env<env::testing::WideEnv>(spec);

  const io::RunContents custom = train_on(dir, "WideRangedLog-v0");
  EXPECT_EQ(custom.status, "completed");
  ASSERT_EQ(custom.number_attributes.count("env_return_min"), 1u);
  EXPECT_EQ(custom.number_attributes.at("env_return_min"), -200.0);
  EXPECT_EQ(custom.number_attributes.at("env_return_max"), 0.5);

  const io::RunContents builtin = train_on(dir, "CartPole-v1");
  EXPECT_EQ(builtin.number_attributes.count("env_return_min"), 0u);
  EXPECT_EQ(builtin.number_attributes.count("env_return_max"), 0u);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace spsarl::run
