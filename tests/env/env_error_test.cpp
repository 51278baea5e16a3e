// Errors from an environment's own code (env_error.hpp): EnvError context from the rollout, the
// once-per-process out-of-bounds warning, env::check_env, and [env.params] in env::make.
#include "spsarl/env/env_error.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "../support/counting_new.hpp"
#include "../support/faulty_env.hpp"
#include "spsarl/env/env_check.hpp"
#include "spsarl/env/observation_filter.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/policy/esn.hpp"
#include "spsarl/policy/rollout.hpp"

namespace spsarl::env {
namespace {

using spsarl::testing::Corridor;
using ::testing::AllOf;
using ::testing::HasSubstr;

void register_corridor() {
  static const bool once = [] {
    register_env<Corridor>(Corridor::spec());
    return true;
  }();
  (void)once;
}

std::vector<std::string>& warnings() {
  static std::vector<std::string> w;
  return w;
}
void capture(std::string_view message) { warnings().emplace_back(message); }

// Installs the capturing handler and re-arms the warnings for one test.
struct CaptureWarnings {
  CaptureWarnings() {
    warnings().clear();
    reset_warnings();
    previous = set_warning_handler(capture);
  }
  ~CaptureWarnings() {
    set_warning_handler(previous);
    reset_warnings();
  }
  WarningHandler previous;
};

Options with_fault(int fault, int step = 3) {
  return Options{.params = {{"fault", static_cast<double>(fault)}, {"fault_step", static_cast<double>(step)}}};
}

// One greedy ESN episode on `e` (the rollout every command runs).
policy::EpisodeResult episode(Env& e, std::uint64_t seed) {
  const ObservationFilter filter(e, ObservationMode::kFull);
  policy::Policy policy(policy::esn_config_for(e, filter, policy::HeadKind::kGreedy), policy::HeadKind::kGreedy);
  const Eigen::VectorXd theta = policy::policy_initial_theta(policy.config(), 1);
  rng::Stream actions(1, rng::Purpose::kAction);
  return policy::run_episode(e, filter, policy, {theta.data(), static_cast<std::size_t>(theta.size())}, seed, actions);
}

std::string episode_error(int fault, std::uint64_t seed) {
  register_corridor();
  const std::unique_ptr<Env> e = make("Corridor-v0", with_fault(fault));
  try {
    (void)episode(*e, seed);
  } catch (const EnvError& err) {
    EXPECT_EQ(err.env_id(), "Corridor-v0");
    EXPECT_EQ(err.seed(), seed);
    return err.what();
  }
  ADD_FAILURE() << "no EnvError for fault " << fault;
  return {};
}

TEST(EnvError, NanObservationNamesIdComponentStepAndSeed) {
  EXPECT_THAT(
      episode_error(1, 12345678901234567890ULL),
      AllOf(HasSubstr("environment 'Corridor-v0'"), HasSubstr("step 3 "), HasSubstr("reset seed 12345678901234567890"),
            HasSubstr("observation component 1 is nan"), HasSubstr("not a diverged policy")));
}

TEST(EnvError, ExceptionsInStepAndResetGetTheContext) {
  EXPECT_THAT(episode_error(2, 7), AllOf(HasSubstr("'Corridor-v0', step 3 of the episode with reset seed 7"),
                                         HasSubstr("step threw: corridor: step failed on purpose")));
  EXPECT_THAT(episode_error(3, 8), AllOf(HasSubstr("'Corridor-v0', reset of the episode with reset seed 8"),
                                         HasSubstr("reset threw: corridor: reset failed on purpose")));
  EXPECT_THAT(episode_error(5, 9),
              AllOf(HasSubstr("step 3 of the episode with reset seed 9"), HasSubstr("reward is nan")));
}

TEST(EnvError, OutOfBoundsObservationWarnsOnceAndChangesNothing) {
  register_corridor();
  const CaptureWarnings capture;
  const std::unique_ptr<Env> e = make("Corridor-v0", with_fault(4, 2));
  const policy::EpisodeResult first = episode(*e, 3);
  EXPECT_GE(first.steps, 3);
  for (std::uint64_t seed = 4; seed < 10; ++seed) (void)episode(*e, seed);
  ASSERT_EQ(warnings().size(), 1U);
  EXPECT_THAT(warnings()[0], AllOf(HasSubstr("'Corridor-v0', step 2 of the episode with reset seed 3"),
                                   HasSubstr("observation component 0 = 1.5 is outside its declared bounds [0, 1]"),
                                   HasSubstr("reported once")));
  // The warning is a side channel: the same episode again gives the same result.
  const policy::EpisodeResult again = episode(*e, 3);
  EXPECT_EQ(again.total_reward, first.total_reward);
  EXPECT_EQ(again.steps, first.steps);
  EXPECT_EQ(warnings().size(), 1U);
}

int g_warnings_seen = 0;
void count_only(std::string_view /*message*/) { ++g_warnings_seen; }

// The check and its one warning allocate nothing: the rollout's no-allocation guarantee holds
// on the step that warns too.
TEST(EnvError, WarningAllocatesNothing) {
  register_corridor();
  const std::unique_ptr<Env> e = make("Corridor-v0");
  const ObservationCheck check(*e);
  const std::vector<double> inside{0.5, 0.0}, outside{1.5, 0.0};
  reset_warnings();
  const WarningHandler previous = set_warning_handler(count_only);
  g_warnings_seen = 0;
  const long before = spsarl::testing::allocation_count();
  for (int t = 1; t <= 100; ++t) check(t % 2 == 0 ? outside : inside, t, 42);
  EXPECT_EQ(spsarl::testing::allocation_count() - before, 0);
  EXPECT_EQ(g_warnings_seen, 1);
  set_warning_handler(previous);
  reset_warnings();
}

TEST(EnvError, ObservationCheckAcceptsInfiniteBoundsButNotInfiniteValues) {
  const std::unique_ptr<Env> cartpole = make("CartPole-v1");  // velocities have infinite bounds
  const ObservationCheck check(*cartpole);
  const CaptureWarnings capture;
  EXPECT_NO_THROW(check(std::vector<double>{0.0, 1e300, 0.0, -1e300}, 1, 0));
  EXPECT_THAT(
      [&] {
        check(std::vector<double>{0.0, std::numeric_limits<double>::infinity(), 0.0, 0.0}, 4, 2);
      },
      ::testing::ThrowsMessage<EnvError>(HasSubstr("component 1 is inf")));
  EXPECT_THROW(check(std::vector<double>{0.0, 0.0}, 1, 0), EnvError);  // wrong size
  EXPECT_TRUE(warnings().empty());
}

TEST(EnvParams, DefaultsFilledUnknownNamesRefused) {
  register_corridor();
  const std::unique_ptr<Env> def = make("Corridor-v0");
  EXPECT_EQ(dynamic_cast<const Corridor&>(*def).length(), 5.0);
  const std::unique_ptr<Env> three = make("Corridor-v0", {.params = {{"length", 3.0}}});
  EXPECT_EQ(dynamic_cast<const Corridor&>(*three).length(), 3.0);
  EXPECT_THAT(
      [] {
        (void)make("Corridor-v0", {.params = {{"lenght", 3.0}}});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(
          AllOf(HasSubstr("no parameter 'lenght'"), HasSubstr("fault, fault_rank, fault_step, length"))));
  EXPECT_THAT(
      [] {
        (void)make("Acrobot-v1", {.params = {{"length", 3.0}}});
      },
      ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("built-in environment declares none")));
  ASSERT_TRUE(registered_spec("Corridor-v0").has_value());
  EXPECT_EQ(registered_spec("Corridor-v0")->params.at("length"), 5.0);
  EXPECT_FALSE(registered_spec("Acrobot-v1").has_value());
  EnvSpec bad = Corridor::spec("BadParam-v0");
  bad.params["no spaces"] = 1.0;
  EXPECT_THAT([&] { register_env<Corridor>(bad); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("parameter name 'no spaces'")));
}

const EnvCheckItem* item(const EnvCheckReport& r, const std::string& name) {
  for (const EnvCheckItem& i : r.items)
    if (i.name == name) return &i;
  return nullptr;
}

TEST(CheckEnv, BuiltinsPass) {
  for (const std::string_view id : builtin_ids()) {
    const EnvCheckReport r = check_env(id, {}, 0, 3);
    EXPECT_TRUE(r.passed()) << id;
    EXPECT_EQ(r.count(EnvCheckItem::Status::kWarn), 0) << id;
    for (const EnvCheckItem& i : r.items)
      EXPECT_EQ(i.status, EnvCheckItem::Status::kOk) << id << ": " << i.name << ": " << i.detail;
  }
}

TEST(CheckEnv, FindsEachFault) {
  register_corridor();
  EXPECT_TRUE(check_env("Corridor-v0", {}, 0, 5).passed());
  const auto failed = [](int fault, const std::string& name, const std::string& text) {
    const EnvCheckReport r = check_env("Corridor-v0", with_fault(fault), 100, 3);
    EXPECT_FALSE(r.passed()) << fault;
    const EnvCheckItem* i = item(r, name);
    ASSERT_NE(i, nullptr) << name;
    EXPECT_EQ(i->status, EnvCheckItem::Status::kFail) << fault;
    EXPECT_THAT(i->detail, HasSubstr(text)) << fault;
  };
  failed(1, "observations", "step 3 of the episode with reset seed 100: observation component 1 is nan");
  failed(2, "step", "step 3 of the episode with reset seed 100: step threw: corridor: step failed on purpose");
  failed(3, "reset", "reset threw: corridor: reset failed on purpose");
  failed(4, "observations", "observation component 0 = 1.5 is outside its bounds [0, 1]");
  failed(5, "step", "the reward is nan");
  const EnvCheckReport unknown = check_env("Corridor-v0", {.params = {{"lenght", 3.0}}}, 0, 1);
  ASSERT_EQ(unknown.items.size(), 1U);
  EXPECT_EQ(unknown.items[0].name, "make");
  EXPECT_THAT(unknown.items[0].detail, HasSubstr("no parameter 'lenght'"));
}

// Draws its start from a counter kept across episodes: not a function of the reset seed.
class Forgetful final : public CustomEnv {
 public:
  Forgetful(const EnvSpec& s, const Options& o) : CustomEnv(s, o) {}
  [[nodiscard]] std::unique_ptr<Env> clone() const override { return std::make_unique<Forgetful>(*this); }

 protected:
  void reset_state(rng::Stream& /*rng*/, std::span<double> state) override { state[0] = 0.1 * (++resets_ % 5); }
  Transition transition(std::span<double> state, int /*action*/, rng::Stream& /*rng*/) override {
    state[0] = std::min(1.0, state[0] + 0.1);
    return {.reward = state[0], .terminated = false};
  }
  void observe(std::span<const double> state, std::span<double> obs, rng::Stream& /*rng*/) override {
    obs[0] = state[0];
    obs[1] = 0.0;
  }

 private:
  int resets_ = 0;
};

TEST(CheckEnv, FindsStateKeptBetweenEpisodes) {
  static const bool once = [] {
    EnvSpec s = Corridor::spec("Forgetful-v0");
    s.params.clear();
    register_env<Forgetful>(s);
    return true;
  }();
  (void)once;
  const EnvCheckReport r = check_env("Forgetful-v0", {}, 0, 3);
  EXPECT_FALSE(r.passed());
  EXPECT_EQ(item(r, "determinism")->status, EnvCheckItem::Status::kFail);
  EXPECT_THAT(item(r, "determinism")->detail, HasSubstr("after other episodes"));
}

}  // namespace
}  // namespace spsarl::env
