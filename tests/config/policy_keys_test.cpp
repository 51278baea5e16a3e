// The [policy] keys of the policy types: which keys each type lists and accepts, the per-reservoir
// arrays of a deep ESN, and the rules that tie a type to the rest of the config.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>

#include "spsarl/config/config.hpp"

namespace spsarl::config {
namespace {

using ::testing::HasSubstr;

const char* kBase = R"(
[run]
name = "t"
iterations = 10
[env]
id = "CartPole-v1"
[policy]
head = "softmax"
)";

std::string error_of(const std::vector<std::string>& sets) {
  try {
    (void)parse_config(kBase, "cfg.toml", sets);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

bool lists(const Config& c, const std::string& key) {
  const Resolved r = c.resolved();
  return std::any_of(r.begin(), r.end(), [&](const auto& kv) { return kv.first == key; });
}

TEST(PolicyKeys, AnEsnConfigResolvesAsBeforeTypesExisted) {
  const Config c = parse_config(kBase, "cfg.toml");
  EXPECT_FALSE(lists(c, "policy.type"));
  EXPECT_FALSE(lists(c, "policy.layers"));
  EXPECT_FALSE(lists(c, "policy.hidden_size"));
  EXPECT_TRUE(lists(c, "policy.reservoir_size"));
  // Writing the defaults out changes nothing, hash included.
  EXPECT_EQ(parse_config(kBase, "cfg.toml", {"policy.type=\"esn\"", "policy.layers=1"}).hash(), c.hash());
}

TEST(PolicyKeys, EachTypeListsItsOwnKeys) {
  const Config gru = parse_config(kBase, "cfg.toml", {"policy.type=\"gru\"", "policy.hidden_size=16"});
  EXPECT_TRUE(lists(gru, "policy.type"));
  EXPECT_TRUE(lists(gru, "policy.hidden_size"));
  EXPECT_TRUE(lists(gru, "policy.layers"));
  EXPECT_FALSE(lists(gru, "policy.reservoir_size"));
  EXPECT_FALSE(lists(gru, "policy.leaking_rate"));
  const Config linear = parse_config(kBase, "cfg.toml", {"policy.type=\"linear\""});
  EXPECT_FALSE(lists(linear, "policy.output_scaling"));
  EXPECT_FALSE(lists(linear, "policy.layers"));
  // The resolved TOML reads back to the same config.
  EXPECT_EQ(parse_config(gru.resolved_toml(), "resolved").hash(), gru.hash());
}

TEST(PolicyKeys, AKeyOfAnotherTypeIsRefused) {
  EXPECT_THAT(error_of({"policy.type=\"gru\"", "policy.reservoir_size=10"}),
              HasSubstr("policy.reservoir_size: does not apply to policy.type 'gru'"));
  EXPECT_THAT(error_of({"policy.hidden_size=10"}), HasSubstr("does not apply to policy.type 'esn'"));
  EXPECT_THAT(error_of({"policy.type=\"linear\"", "policy.layers=2"}), HasSubstr("does not apply"));
  EXPECT_THAT(error_of({"policy.type=\"rnn\""}), HasSubstr("'rnn' is not one of: esn, gru, lstm, mlp, linear"));
}

TEST(PolicyKeys, DeepEsnTakesOneLeakAndRadiusPerReservoir) {
  const Config c = parse_config(kBase, "cfg.toml",
                                {"policy.layers=2", "policy.leaking_rate=[0.5, 0.2]", "policy.spectral_radius=0.9"});
  EXPECT_EQ(c.policy.leaking_rates, (std::vector<double>{0.5, 0.2}));
  EXPECT_TRUE(c.policy.spectral_radii.empty());
  EXPECT_TRUE(lists(c, "policy.layers"));
  const Resolved r = c.resolved();
  const auto it = std::find_if(r.begin(), r.end(), [](const auto& kv) { return kv.first == "policy.leaking_rate"; });
  ASSERT_NE(it, r.end());
  EXPECT_EQ(it->second, "[0.5, 0.2]");
  EXPECT_EQ(parse_config(c.resolved_toml(), "resolved").hash(), c.hash());
  EXPECT_THAT(error_of({"policy.layers=3", "policy.leaking_rate=[0.5, 0.2]"}),
              HasSubstr("gives 2 values for policy.layers = 3 reservoirs"));
  EXPECT_THAT(error_of({"policy.layers=2", "policy.leaking_rate=[0.5, 1.5]"}), HasSubstr("policy.leaking_rate[1]"));
  EXPECT_THAT(error_of({"policy.leaking_rate=[]"}), HasSubstr("one value per reservoir"));
}

TEST(PolicyKeys, TypesThatTheRestOfTheConfigRulesOut) {
  EXPECT_THAT(error_of({"policy.type=\"lstm\"", "run.method=\"actor_critic\""}),
              HasSubstr("the baselines learn readouts on one fixed ESN reservoir"));
  EXPECT_THAT(error_of({"policy.type=\"mlp\"", "spsa.keep_sparsity=true"}), HasSubstr("spsa.keep_sparsity"));
}

}  // namespace
}  // namespace spsarl::config
