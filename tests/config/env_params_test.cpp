// [env.params]: parameters of a registered environment in a config, checked like every key
// (unknown names refused with the closest one), resolved and hashed only when set.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>

#include "../support/faulty_env.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/env/registry.hpp"

namespace spsarl::config {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const char* kCorridor = R"(
[run]
iterations = 3
[env]
id = "Corridor-v0"
)";

void register_corridor() {
  static const bool once = [] {
    env::register_env<testing::Corridor>(testing::Corridor::spec());
    return true;
  }();
  (void)once;
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    (void)parse_config(text, "cfg.toml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigEnvParams, FromTableAndSetReachTheOptions) {
  register_corridor();
  const Config table =
      parse_config(std::string(kCorridor) + "[env.params]\nlength = 3\nfault_step = 2.5\n", "cfg.toml");
  EXPECT_EQ(table.env.params, (std::map<std::string, double>{{"fault_step", 2.5}, {"length", 3.0}}));
  const Config set = parse_config(kCorridor, "cfg.toml", {"env.params.length=3", "env.params.fault_step=2.5"});
  EXPECT_EQ(set.env.params, table.env.params);
  EXPECT_EQ(set.hash(), table.hash());
  const env::Options o = set.env.options();
  EXPECT_EQ(o.params.at("length"), 3.0);
  // A --set on top of the table replaces the value.
  const Config both =
      parse_config(std::string(kCorridor) + "[env.params]\nlength = 3\n", "cfg.toml", {"env.params.length=4"});
  EXPECT_EQ(both.env.params.at("length"), 4.0);
}

TEST(ConfigEnvParams, ResolvedHashedAndRoundTripped) {
  register_corridor();
  const Config none = parse_config(kCorridor, "cfg.toml");
  for (const auto& [key, value] : none.resolved()) EXPECT_EQ(key.find("env.params"), std::string::npos) << key;
  const Config three = parse_config(kCorridor, "cfg.toml", {"env.params.length=3"});
  EXPECT_NE(none.hash(), three.hash());
  const Resolved r = three.resolved();
  EXPECT_NE(std::find(r.begin(), r.end(), std::pair<std::string, std::string>{"env.params.length", "3"}), r.end());
  EXPECT_THAT(three.resolved_toml(), HasSubstr("\nparams.length = 3\n"));
  const Config again = parse_config(three.resolved_toml(), "resolved");
  EXPECT_EQ(again.resolved(), r);
  EXPECT_EQ(again.hash(), three.hash());
  EXPECT_THAT(diff_resolved(none.resolved(), r), ::testing::ElementsAre(HasSubstr("env.params.length")));
}

TEST(ConfigEnvParams, RefusedWithAMessage) {
  register_corridor();
  EXPECT_THAT(
      error_of(kCorridor, {"env.params.lenght=3"}),
      AllOf(HasSubstr("--set env.params.lenght=3: env.params.lenght: unknown parameter of Corridor-v0"),
            HasSubstr("did you mean length?"), HasSubstr("its parameters: fault, fault_rank, fault_step, length")));
  EXPECT_THAT(error_of(std::string(kCorridor) + "[env.params]\nwidth = 1\n"),
              AllOf(HasSubstr("cfg.toml: env.params.width: unknown parameter")));
  EXPECT_THAT(error_of(kCorridor, {"env.params.length=abc"}),
              HasSubstr("env.params.length: must be a number, got a string"));
  EXPECT_THAT(error_of(kCorridor, {"env.params.length=true"}), HasSubstr("must be a number, got a boolean"));
  EXPECT_THAT(error_of(kCorridor, {"env.params.length=nan"}), HasSubstr("must be finite"));
  EXPECT_THAT(error_of(std::string(kCorridor) + "params = 3\n"), HasSubstr("env.params: must be a table"));
  EXPECT_THAT(error_of(kCorridor, {"env.params.=3"}), HasSubstr("expected env.params.NAME=value"));
  // The factory's own check of a value, when the config is checked.
  EXPECT_THAT(error_of(kCorridor, {"env.params.length=0.25"}), HasSubstr("length must be > 0.5"));
  // A built-in environment has none.
  EXPECT_THAT(error_of("[env]\nid = \"CartPole-v1\"\n[env.params]\nlength = 3\n"),
              HasSubstr("env.params.length: CartPole-v1 takes no parameters"));
}

}  // namespace
}  // namespace spsarl::config
