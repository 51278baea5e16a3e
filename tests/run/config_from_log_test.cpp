// run::config_from_log: a run's config rebuilt from its log, from the resolved TOML or (older
// logs) from the config/ group, and the refusals: another run, a damaged or foreign file.
#include "spsarl/run/config_from_log.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fstream>

#include "spsarl/runlog/run_log.hpp"

namespace spsarl::run {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

const char* kFile = R"(# the quickstart, shortened
[run]
name = "quick"
iterations = 7
[env]
id = "MountainCar-v0"
[spsa]
l = { output = 5e-5, all = 1e-5 }
c = 0.25
)";

class ConfigFromLog : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("spsarl_config_from_log_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A log of `c` as the run layer writes it; `legacy` leaves the resolved TOML out, as before it
  // existed.
  fs::path write_log(const config::Config& c, bool legacy = false, const std::string& file = "run.h5") {
    io::RunInfo info;
    info.name = "quick-all-seed" + std::to_string(c.run.seed);
    info.config_toml = c.original_text;
    info.config_hash = c.hash();
    info.resolved = c.resolved();
    info.config_resolved_toml = legacy ? "" : c.resolved_toml();
    info.seed = c.run.seed;
    info.method = "spsa";
    info.variant = "all";
    info.layout = {optim::Block{"W_a", 0, 1, 2}};
    info.theta_initial = Eigen::VectorXd::Zero(2);
    const fs::path p = dir_ / file;
    io::RunLog::open(p, info, io::OpenMode::kCreate).close();
    return p;
  }
  fs::path dir_;
};

config::Config original() {
  return config::parse_config(kFile, "quick.toml", {"run.seed=12", "spsa.directions=3", "env.max_episode_steps=150"});
}

TEST_F(ConfigFromLog, RebuildsTheResolvedConfigAndKeepsTheFileText) {
  const config::Config c = original();
  for (const bool legacy : {false, true}) {
    SCOPED_TRACE(legacy ? "from config/" : "from config_resolved_toml");
    const fs::path p = write_log(c, legacy, legacy ? "old.h5" : "new.h5");
    const config::Config back = config_from_log(p);
    EXPECT_EQ(back.resolved(), c.resolved());
    EXPECT_EQ(back.hash(), c.hash());
    EXPECT_EQ(back.run.seed, 12u);
    EXPECT_EQ(back.spsa.directions, 3);
    EXPECT_EQ(back.original_text, kFile);  // what the re-created run's log records as config_toml
    EXPECT_THAT(back.source_name, HasSubstr(p.string()));
    EXPECT_TRUE(back.overrides.empty());
  }
}

TEST_F(ConfigFromLog, OverridesApplyOnTop) {
  const fs::path p = write_log(original());
  const config::Config c = config_from_log(p, std::nullopt, {"run.seed=13"}, {"--seed 13"});
  EXPECT_EQ(c.run.seed, 13u);
  EXPECT_EQ(c.spsa.directions, 3);
  EXPECT_EQ(c.overrides, std::vector<std::string>{"run.seed=13"});
  EXPECT_THAT(
      [&] { (void)config_from_log(p, std::nullopt, {"spsa.c=-1"}, {"--set spsa.c=-1"}); },
      ::testing::ThrowsMessage<config::ConfigError>(AllOf(HasSubstr("--set spsa.c=-1"), HasSubstr("positive"))));
}

TEST_F(ConfigFromLog, RunNameMustMatch) {
  const fs::path p = write_log(original());
  EXPECT_NO_THROW((void)config_from_log(p, std::string("quick-all-seed12")));
  EXPECT_THAT([&] { (void)config_from_log(p, std::string("quick-all-seed1")); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  AllOf(HasSubstr("holds run 'quick-all-seed12'"), HasSubstr("not 'quick-all-seed1'"))));
}

TEST_F(ConfigFromLog, RefusesAResolvedTomlThatDisagreesWithTheConfigGroup) {
  config::Config c = original();
  const fs::path p = dir_ / "odd.h5";
  {
    io::RunInfo i;
    i.name = "quick-all-seed12";
    i.resolved = c.resolved();
    c.spsa.directions = 4;  // the TOML says 4, config/ says 3
    i.config_resolved_toml = c.resolved_toml();
    i.layout = {optim::Block{"W_a", 0, 1, 1}};
    i.theta_initial = Eigen::VectorXd::Zero(1);
    io::RunLog::open(p, i, io::OpenMode::kCreate).close();
  }
  EXPECT_THAT([&] { (void)config_from_log(p); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr("spsa.directions: 3 -> 4")));
}

// A log written before the plateau escape existed ran plain SPSA: it is rebuilt with the rule off,
// whatever the default is now; a log that records the key keeps its value.
TEST_F(ConfigFromLog, ALogOlderThanThePlateauEscapeIsRebuiltWithoutIt) {
  const config::Config c = config::parse_config(kFile, "quick.toml", {"spsa.plateau_patience=7"});
  config::Resolved before_rule;
  for (const auto& kv : c.resolved())
    if (!kv.first.starts_with("spsa.plateau_")) before_rule.push_back(kv);
  ASSERT_EQ(before_rule.size() + 3, c.resolved().size());
  for (const bool legacy : {false, true}) {
    SCOPED_TRACE(legacy);
    const fs::path p = dir_ / (legacy ? "old-legacy.h5" : "old.h5");
    io::RunInfo i;
    i.name = "quick-all-seed0";
    i.resolved = before_rule;
    i.config_resolved_toml = legacy ? "" : config::resolved_toml(before_rule);
    i.layout = {optim::Block{"W_a", 0, 1, 1}};
    i.theta_initial = Eigen::VectorXd::Zero(1);
    io::RunLog::open(p, i, io::OpenMode::kCreate).close();
    const config::Config back = config_from_log(p);
    EXPECT_EQ(back.spsa.plateau_patience, 0);
    EXPECT_EQ(back.spsa.c, 0.25);
  }
  EXPECT_EQ(config_from_log(write_log(c)).spsa.plateau_patience, 7);
}

TEST_F(ConfigFromLog, DamagedOrForeignFilesAreRefused) {
  const fs::path good = write_log(original());
  const fs::path cut = dir_ / "cut.h5";
  {
    std::ifstream in(good, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  }
  EXPECT_TRUE(is_run_log(cut));  // the signature is there; the content is not
  EXPECT_THAT([&] { (void)config_from_log(cut); }, ::testing::Throws<io::RunLogFormatError>());
  EXPECT_THAT([&] { (void)config_from_log(dir_ / "missing.h5"); },
              ::testing::ThrowsMessage<io::RunLogError>(HasSubstr("does not exist")));
}

TEST_F(ConfigFromLog, IsRunLogLooksAtTheSignatureOnly) {
  const fs::path log = write_log(original());
  const fs::path renamed = dir_ / "log_without_extension";
  fs::copy_file(log, renamed);
  EXPECT_TRUE(is_run_log(log));
  EXPECT_TRUE(is_run_log(renamed));
  std::ofstream(dir_ / "fake.h5") << kFile;  // an extension is not a signature
  EXPECT_FALSE(is_run_log(dir_ / "fake.h5"));
  EXPECT_FALSE(is_run_log(dir_ / "nothing.h5"));
  EXPECT_FALSE(is_run_log(dir_));
  const fs::path fifo = dir_ / "fifo.h5";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_FALSE(is_run_log(fifo));  // and returns at once: a FIFO is never opened
  // After a 512-byte user block, as HDF5 allows.
  std::ifstream in(log, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::ofstream(dir_ / "ublock.h5", std::ios::binary) << std::string(512, ' ') << bytes;
  EXPECT_TRUE(is_run_log(dir_ / "ublock.h5"));
}

}  // namespace
}  // namespace spsarl::run
