// User-defined environments: env::CustomEnv, env::EnvSpec checks and env::register_env.
// Each test registers ids of its own (registration is process-wide and permanent).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "spsarl/env/custom_env.hpp"
#include "spsarl/env/observation_filter.hpp"
#include "spsarl/env/registry.hpp"
#include "wide_env.hpp"

namespace spsarl::env {
namespace {

using ::testing::HasSubstr;
using testing::WideEnv;

std::vector<double> copy(std::span<const double> s) { return {s.begin(), s.end()}; }

TEST(CustomEnv, ImplementsTheSpacesOfItsSpec) {
  const WideEnv e(WideEnv::spec(true), {});
  EXPECT_EQ(e.id(), "WideContinuous-v0");
  EXPECT_EQ(e.observation_dim(), 30);
  EXPECT_EQ(e.observation_low().size(), 30u);
  EXPECT_EQ(e.action_type(), ActionType::kContinuous);
  EXPECT_EQ(e.action_dim(), 3);
  EXPECT_EQ(e.num_actions(), 0);
  EXPECT_EQ(e.position_indices().size(), 29u);
  EXPECT_EQ(e.max_episode_steps(), 150);
  EXPECT_EQ(e.state().size(), 2u);
  const WideEnv d(WideEnv::spec(false), {.max_episode_steps = 7});
  EXPECT_EQ(d.action_type(), ActionType::kDiscrete);
  EXPECT_EQ(d.num_actions(), 3);
  EXPECT_EQ(d.action_dim(), 0);
  EXPECT_EQ(d.max_episode_steps(), 7);
  EXPECT_THROW(WideEnv(WideEnv::spec(false), {.max_episode_steps = 0}), std::invalid_argument);
}

TEST(CustomEnv, EpisodesAreKeyedByTheResetSeed) {
  WideEnv a(WideEnv::spec(false), {}), b(WideEnv::spec(false), {});
  const std::vector<double> a0 = copy(a.reset(5)), b0 = copy(b.reset(5));
  EXPECT_EQ(a0, b0);
  EXPECT_NE(copy(a.reset(6)), a0);  // another seed, other noise channels
  a.reset(5);
  for (int t = 0; t < 20; ++t) {
    const StepResult ra = a.step(t % 3), rb = b.step(t % 3);
    EXPECT_EQ(ra.reward, rb.reward);
    EXPECT_EQ(copy(a.observation()), copy(b.observation()));
  }
  const std::unique_ptr<Env> c = a.clone();  // a clone continues the same stream
  EXPECT_EQ(copy(c->observation()), copy(a.observation()));
  c->step(0);
  a.step(0);
  EXPECT_EQ(copy(c->observation()), copy(a.observation()));
}

TEST(CustomEnv, TimeLimitAndStrictOrder) {
  WideEnv e(WideEnv::spec(false), {.max_episode_steps = 4});
  EXPECT_THAT([&] { (void)e.step(1); }, ::testing::ThrowsMessage<std::logic_error>(HasSubstr("before reset")));
  e.reset(0);
  StepResult r;
  for (int t = 0; t < 4; ++t) {
    EXPECT_FALSE(r.done());
    r = e.step(1);  // no push: never terminates
  }
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(e.elapsed_steps(), 4);
  EXPECT_THAT([&] { (void)e.step(1); }, ::testing::ThrowsMessage<std::logic_error>(HasSubstr("after the episode ended")));
  e.set_state(std::vector<double>{0.0, 0.0}, 0);
  EXPECT_NO_THROW((void)e.step(1));
  EXPECT_THROW(e.set_state(std::vector<double>{0.0}), std::invalid_argument);
}

TEST(CustomEnv, ChecksAndClipsActions) {
  WideEnv d(WideEnv::spec(false), {});
  d.reset(1);
  EXPECT_THAT([&] { (void)d.step(3); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("0..2")));
  EXPECT_THROW((void)d.step(std::vector<double>{0.0}), std::invalid_argument);
  WideEnv c(WideEnv::spec(true), {});
  c.reset(1);
  EXPECT_THROW((void)c.step(1), std::invalid_argument);
  EXPECT_THROW((void)c.step(std::vector<double>{0.0, 0.0}), std::invalid_argument);
  EXPECT_THROW((void)c.step(std::vector<double>{0.0, std::numeric_limits<double>::quiet_NaN(), 0.0}),
               std::invalid_argument);
  (void)c.step(std::vector<double>{5.0, -5.0, std::numeric_limits<double>::infinity()});
  EXPECT_EQ(c.last_action[0], 1.0);
  EXPECT_EQ(c.last_action[1], -2.0);
  EXPECT_EQ(c.last_action[2], 3.0);
}

TEST(CustomEnv, ThePositionsViewKeepsTheSpecsIndices) {
  const WideEnv e(WideEnv::spec(false), {});
  const ObservationFilter positions(e, ObservationMode::kPositions);
  EXPECT_EQ(positions.output_dim(), 29);
  EXPECT_EQ(std::count(positions.kept_indices().begin(), positions.kept_indices().end(), 1), 0);
  const ObservationFilter full(e, ObservationMode::kFull);
  EXPECT_EQ(full.output_dim(), 30);
  EXPECT_EQ(full.mean()[1], 0.0);  // the unbounded velocity passes through
  EXPECT_EQ(full.sd()[1], 1.0);
  std::vector<double> obs(30, 1.0), out(30);
  full.apply(obs, out);
  EXPECT_DOUBLE_EQ(out[0], 1.0 / (2.0 / std::sqrt(12.0)));
}

// Each broken spec is refused with its id and the reason.
TEST(EnvSpec, ValidateRefusesInconsistentSpecs) {
  struct Case {
    const char* what;
    void (*edit)(EnvSpec&);
  };
  const Case cases[] = {
      {"the id is empty", [](EnvSpec& s) { s.id.clear(); }},
      {"whitespace", [](EnvSpec& s) { s.id = "a b"; }},
      {"observation space is empty", [](EnvSpec& s) { s.observation_low.clear(), s.observation_high.clear(), s.position_indices.clear(); }},
      {"observation_low has 30 values but observation_high has 29", [](EnvSpec& s) { s.observation_high.pop_back(); }},
      {"observation bound 3: low", [](EnvSpec& s) { s.observation_low[3] = 2.0; }},
      {"is NaN", [](EnvSpec& s) { s.observation_high[0] = std::numeric_limits<double>::quiet_NaN(); }},
      {"position_indices is empty", [](EnvSpec& s) { s.position_indices.clear(); }},
      {"position index 30 is outside 0..29", [](EnvSpec& s) { s.position_indices.push_back(30); }},
      {"position index 2 is repeated", [](EnvSpec& s) { s.position_indices.push_back(2); }},
      {"no action space", [](EnvSpec& s) { s.action_low.clear(), s.action_high.clear(); }},
      {"has no action bounds", [](EnvSpec& s) { s.num_actions = 2; }},
      {"must be a finite interval", [](EnvSpec& s) { s.action_high[1] = std::numeric_limits<double>::infinity(); }},
      {"must be a finite interval", [](EnvSpec& s) { s.action_high[0] = s.action_low[0]; }},
      {"num_actions is negative", [](EnvSpec& s) { s.num_actions = -1, s.action_low.clear(), s.action_high.clear(); }},
      {"state_dim", [](EnvSpec& s) { s.state_dim = 0; }},
      {"max_episode_steps", [](EnvSpec& s) { s.max_episode_steps = 0; }},
  };
  EXPECT_NO_THROW(validate(WideEnv::spec(true)));
  for (const Case& c : cases) {
    EnvSpec s = WideEnv::spec(true);
    c.edit(s);
    EXPECT_THAT([&] { validate(s); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr(c.what))) << c.what;
  }
}

TEST(Registry, RegisteredEnvironmentsAreMadeLikeBuiltIns) {
  register_env<WideEnv>(WideEnv::spec(false, "WideReg-v0"));
  const std::vector<std::string> ids = registered_ids();
  ASSERT_EQ(ids.size(), builtin_ids().size() + 1);
  EXPECT_EQ(ids.back(), "WideReg-v0");
  EXPECT_TRUE(std::equal(builtin_ids().begin(), builtin_ids().end(), ids.begin()));
  const std::unique_ptr<Env> e = make("WideReg-v0", {.max_episode_steps = 9});
  EXPECT_EQ(e->id(), "WideReg-v0");
  EXPECT_EQ(e->observation_dim(), 30);
  EXPECT_EQ(e->max_episode_steps(), 9);
  EXPECT_EQ(make("WideReg-v0")->max_episode_steps(), 150);
  EXPECT_THROW((void)make("WideReg-v0", {.max_episode_steps = -1}), std::invalid_argument);
  try {
    (void)make("WideReg-v1");
    FAIL() << "no exception";
  } catch (const std::invalid_argument& ex) {
    EXPECT_THAT(ex.what(), HasSubstr("WideReg-v0"));  // the known ids include the registered one
    EXPECT_THAT(ex.what(), HasSubstr("Acrobot-v1"));
  }
}

TEST(Registry, RefusesTakenIdsAndBadSpecs) {
  register_env<WideEnv>(WideEnv::spec(true, "WideTaken-v0"));
  EXPECT_THAT([] { register_env<WideEnv>(WideEnv::spec(true, "WideTaken-v0")); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("already registered")));
  EXPECT_THAT([] { register_env<WideEnv>(WideEnv::spec(true, "CartPole-v1")); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("built-in")));
  EnvSpec bad = WideEnv::spec(true, "WideBad-v0");
  bad.state_dim = 0;
  EXPECT_THROW(register_env<WideEnv>(bad), std::invalid_argument);
  EXPECT_THROW(register_env(WideEnv::spec(true, "WideNoFactory-v0"), nullptr), std::invalid_argument);
  const std::vector<std::string> ids = registered_ids();
  EXPECT_EQ(std::count(ids.begin(), ids.end(), "WideBad-v0"), 0);
}

// The registry checks each instance against its spec: a factory that builds something else is
// reported by `make` (i.e. when a config is checked), not in the middle of a run.
TEST(Registry, MakeReportsAnInstanceThatDiffersFromItsSpec) {
  const EnvSpec declared = WideEnv::spec(false, "WideLies-v0");
  register_env(declared, [](const EnvSpec& s, const Options& o) -> std::unique_ptr<Env> {
    EnvSpec other = s;
    other.position_indices.pop_back();
    return std::make_unique<WideEnv>(other, o);
  });
  EXPECT_THAT([] { (void)make("WideLies-v0"); },
              ::testing::ThrowsMessage<std::invalid_argument>(
                  ::testing::AllOf(HasSubstr("WideLies-v0"), HasSubstr("does not match its registered spec"), HasSubstr("position"))));
  register_env(WideEnv::spec(false, "WideNull-v0"), [](const EnvSpec&, const Options&) { return std::unique_ptr<Env>(); });
  EXPECT_THAT([] { (void)make("WideNull-v0"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("returned no environment")));
}

TEST(EnvSpec, SpecOfABuiltIn) {
  const EnvSpec s = spec_of(*make("MountainCarContinuous-v0"));
  EXPECT_EQ(s.id, "MountainCarContinuous-v0");
  EXPECT_EQ(s.observation_dim(), 2);
  EXPECT_EQ(s.position_indices, std::vector<int>{0});
  EXPECT_EQ(s.action_dim(), 1);
  EXPECT_EQ(s.state_dim, 2);
  EXPECT_EQ(s.max_episode_steps, 999);
  EXPECT_NO_THROW(validate(s));
}

}  // namespace
}  // namespace spsarl::env
