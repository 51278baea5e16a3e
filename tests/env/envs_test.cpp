// Behaviour of the five environments: episode protocol, time limit, termination, clipping,
// walls, wraps, action validation and seeding.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "spsarl/env/acrobot.hpp"
#include "spsarl/env/cartpole.hpp"
#include "spsarl/env/mountain_car.hpp"
#include "spsarl/env/mountain_car_continuous.hpp"
#include "spsarl/env/pendulum.hpp"
#include "spsarl/env/registry.hpp"

namespace spsarl::env {
namespace {

using ::testing::HasSubstr;

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "(no exception)";
}

StepResult step_any(Env& env, int i) {
  if (env.action_type() == ActionType::kDiscrete) return env.step(i % env.num_actions());
  const std::array<double, 1> a = {(i % 3) - 1.0};
  return env.step(a);
}

TEST(Envs, DefaultTimeLimitsAndTruncation) {
  const std::vector<std::pair<std::string_view, int>> limits = {{"Acrobot-v1", 500},
                                                                {"MountainCar-v0", 200},
                                                                {"MountainCarContinuous-v0", 999},
                                                                {"CartPole-v1", 500},
                                                                {"Pendulum-v1", 200}};
  for (const auto& [id, limit] : limits) {
    SCOPED_TRACE(std::string(id));
    auto env = make(id);
    EXPECT_EQ(env->max_episode_steps(), limit);
    EXPECT_EQ(env->id(), id);
  }
  // Pendulum never terminates, so it runs exactly to the limit.
  Pendulum p({.max_episode_steps = 7});
  p.reset(1);
  for (int i = 1; i <= 7; ++i) {
    const StepResult r = p.step_value(0.5f);
    EXPECT_FALSE(r.terminated);
    EXPECT_EQ(r.truncated, i == 7);
    EXPECT_EQ(p.elapsed_steps(), i);
  }
  EXPECT_TRUE(p.episode_over());
}

TEST(Envs, StepBeforeResetAndAfterDoneThrowLogicError) {
  MountainCar mc({.max_episode_steps = 2});
  EXPECT_THAT(message_of([&] { mc.step(1); }), HasSubstr("before reset"));
  mc.reset(3);
  mc.step(1);
  EXPECT_TRUE(mc.step(1).truncated);
  EXPECT_THROW(mc.step(1), std::logic_error);
  EXPECT_THAT(message_of([&] { mc.step(1); }), HasSubstr("after the episode ended"));
  mc.reset(3);  // reset makes it steppable again
  EXPECT_NO_THROW(mc.step(1));
}

TEST(Envs, MountainCarTerminatesAtTheGoal) {
  MountainCar mc;
  mc.reset(0);
  const std::array<double, 2> s = {0.49, 0.02};
  mc.set_state(s, 10);
  const StepResult r = mc.step(2);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_EQ(mc.elapsed_steps(), 11);
}

TEST(Envs, TerminatedAndTruncatedOnTheSameStep) {
  MountainCar mc;
  const std::array<double, 2> s = {0.49, 0.02};
  mc.set_state(s, MountainCar::kDefaultMaxEpisodeSteps - 1);
  const StepResult r = mc.step(2);
  EXPECT_TRUE(r.terminated);
  EXPECT_TRUE(r.truncated);
  EXPECT_TRUE(r.done());
}

TEST(Envs, MountainCarLeftWallStopsTheCar) {
  MountainCar mc;
  const std::array<double, 2> s = {-1.19, -0.05};
  mc.set_state(s, 0);
  mc.step(0);
  EXPECT_EQ(mc.state()[0], MountainCar::kMinPosition);
  EXPECT_EQ(mc.state()[1], 0.0);

  MountainCarContinuous mcc;
  mcc.set_state(s, 0);
  mcc.step_value(-1.0f);
  EXPECT_EQ(mcc.state()[0], static_cast<double>(static_cast<float>(-1.2)));
  EXPECT_EQ(mcc.state()[1], 0.0);
}

TEST(Envs, MountainCarSpeedClip) {
  MountainCar mc;
  const std::array<double, 2> s = {-0.5, 0.0699};
  mc.set_state(s, 0);
  mc.step(2);
  EXPECT_EQ(mc.state()[1], MountainCar::kMaxSpeed);
}

TEST(Envs, ContinuousActionsAreClippedButCharged) {
  MountainCarContinuous a;
  MountainCarContinuous b;
  const std::array<double, 2> s = {-0.5, 0.0};
  a.set_state(s, 0);
  b.set_state(s, 0);
  const std::array<double, 1> big = {3.0};
  const std::array<double, 1> one = {1.0};
  const StepResult ra = a.step(big);
  const StepResult rb = b.step(one);
  EXPECT_EQ(a.state()[0], b.state()[0]);  // dynamics see the clipped force
  EXPECT_EQ(a.state()[1], b.state()[1]);
  EXPECT_DOUBLE_EQ(ra.reward, -0.9);  // Gymnasium charges the unclipped action
  EXPECT_DOUBLE_EQ(rb.reward, -0.1);

  Pendulum p;
  Pendulum q;
  const std::array<double, 2> ps = {0.3, 0.1};
  p.set_state(ps, 0);
  q.set_state(ps, 0);
  const std::array<double, 1> low = {-100.0};
  const std::array<double, 1> bound = {-2.0};
  const StepResult rp = p.step(low);
  const StepResult rq = q.step(bound);
  EXPECT_EQ(p.state()[1], q.state()[1]);
  EXPECT_EQ(rp.reward, rq.reward);  // Pendulum charges the clipped torque
}

TEST(Envs, PendulumSpeedClip) {
  Pendulum p;
  const std::array<double, 2> s = {1.5, 7.99};
  p.set_state(s, 0);
  p.step_value(2.0f);
  EXPECT_EQ(p.state()[1], Pendulum::kMaxSpeed);
}

TEST(Envs, AcrobotWrapsAngles) {
  Acrobot a;
  // Angles far outside [-π, π]: the wrap loops as many times as needed.
  const std::array<double, 4> s = {13.0, -20.0, 0.0, 0.0};
  a.set_state(s, 0);
  a.step(1);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(a.state()[static_cast<std::size_t>(i)], -std::numbers::pi);
    EXPECT_LE(a.state()[static_cast<std::size_t>(i)], std::numbers::pi);
  }
  // Speeds are bounded at 4π and 9π (the reference data pin down exactly where).
  const std::array<double, 4> fast = {0.0, 0.0, 100.0, -100.0};
  a.set_state(fast, 0);
  a.step(2);
  EXPECT_LE(std::fabs(a.state()[2]), Acrobot::kMaxVel1);
  EXPECT_LE(std::fabs(a.state()[3]), Acrobot::kMaxVel2);
  EXPECT_TRUE(std::fabs(a.state()[2]) == Acrobot::kMaxVel1 ||
              std::fabs(a.state()[3]) == Acrobot::kMaxVel2);
}

TEST(Envs, AcrobotTerminatesWithRewardZero) {
  Acrobot a;
  // Both links pointing up: the tip is at height 2 > 1.
  const std::array<double, 4> s = {std::numbers::pi - 0.01, 0.0, 0.0, 0.0};
  a.set_state(s, 0);
  const StepResult r = a.step(1);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 0.0);
}

TEST(Envs, CartPoleTerminatesOnAngleAndPosition) {
  CartPole c;
  const std::array<double, 4> tilted = {0.0, 0.0, 0.2, 1.0};
  c.set_state(tilted, 0);
  StepResult r = c.step(1);
  EXPECT_TRUE(r.terminated);
  EXPECT_EQ(r.reward, 1.0);
  const std::array<double, 4> edge = {2.399, 1.0, 0.0, 0.0};
  c.set_state(edge, 0);
  r = c.step(1);
  EXPECT_TRUE(r.terminated);
}

TEST(Envs, InvalidDiscreteActionsNameIdActionAndRange) {
  Acrobot a;
  a.reset(1);
  const std::string m = message_of([&] { a.step(3); });
  EXPECT_THAT(m, HasSubstr("Acrobot-v1"));
  EXPECT_THAT(m, HasSubstr("action 3"));
  EXPECT_THAT(m, HasSubstr("0..2"));
  EXPECT_THROW(a.step(-1), std::invalid_argument);
  CartPole c;
  c.reset(1);
  EXPECT_THAT(message_of([&] { c.step(2); }), HasSubstr("0..1"));
  const std::array<double, 1> x = {0.0};
  EXPECT_THAT(message_of([&] { c.step(x); }), HasSubstr("discrete action space"));
  // A rejected action does not count as a step.
  EXPECT_EQ(c.elapsed_steps(), 0);
}

TEST(Envs, InvalidContinuousActions) {
  MountainCarContinuous m;
  m.reset(1);
  const std::array<double, 1> nan = {std::numeric_limits<double>::quiet_NaN()};
  EXPECT_THAT(message_of([&] { m.step(nan); }), HasSubstr("NaN"));
  const std::array<double, 2> two = {0.0, 0.0};
  EXPECT_THAT(message_of([&] { m.step(two); }), HasSubstr("2 values, expected 1"));
  EXPECT_THAT(message_of([&] { m.step(std::span<const double>()); }),
              HasSubstr("0 values, expected 1"));
  EXPECT_THAT(message_of([&] { m.step(1); }), HasSubstr("continuous action space"));
  EXPECT_THROW(m.step(nan), std::invalid_argument);
  EXPECT_EQ(m.elapsed_steps(), 0);
}

TEST(Envs, SetStateValidatesSize) {
  CartPole c;
  const std::array<double, 3> three = {0, 0, 0};
  EXPECT_THAT(message_of([&] { c.set_state(three); }), HasSubstr("has 4"));
}

TEST(Envs, ResetDrawsFromGymnasiumRanges) {
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    Acrobot a;
    a.reset(seed);
    for (double s : a.state()) {
      EXPECT_LE(std::fabs(s), 0.1);
      EXPECT_EQ(s, static_cast<double>(static_cast<float>(s)));  // float32, as in Gymnasium
    }
    MountainCar m;
    m.reset(seed);
    EXPECT_GE(m.state()[0], -0.6);
    EXPECT_LT(m.state()[0], -0.4);
    EXPECT_EQ(m.state()[1], 0.0);
    CartPole c;
    c.reset(seed);
    for (double s : c.state()) EXPECT_LE(std::fabs(s), 0.05);
    Pendulum p;
    p.reset(seed);
    EXPECT_LE(std::fabs(p.state()[0]), std::numbers::pi);
    EXPECT_LE(std::fabs(p.state()[1]), 1.0);
  }
}

TEST(Envs, ObservationsAreFloat32) {
  for (std::string_view id : builtin_ids()) {
    auto env = make(id);
    env->reset(5);
    for (int i = 0; i < 50; ++i) {
      if (step_any(*env, i).done()) break;
      for (double o : env->observation()) {
        EXPECT_EQ(o, static_cast<double>(static_cast<float>(o))) << id;
      }
    }
  }
}

std::vector<double> trajectory(Env& env, std::uint64_t seed) {
  std::vector<double> out;
  const auto first = env.reset(seed);
  out.assign(first.begin(), first.end());
  for (int i = 0; i < 100; ++i) {
    const StepResult r = step_any(env, i * 7 + 3);
    out.insert(out.end(), env.observation().begin(), env.observation().end());
    out.push_back(r.reward);
    if (r.done()) break;
  }
  return out;
}

TEST(Envs, SameSeedSameTrajectoryDifferentSeedDifferent) {
  for (std::string_view id : builtin_ids()) {
    SCOPED_TRACE(std::string(id));
    auto a = make(id);
    auto b = make(id);
    EXPECT_EQ(trajectory(*a, 42), trajectory(*b, 42));
    EXPECT_EQ(trajectory(*a, 42), trajectory(*a, 42));  // reset starts afresh
    EXPECT_NE(trajectory(*a, 42), trajectory(*b, 43));
  }
}

TEST(Envs, CloneCopiesStateAndContinuesIdentically) {
  for (std::string_view id : builtin_ids()) {
    SCOPED_TRACE(std::string(id));
    auto a = make(id, {.max_episode_steps = 50});
    a->reset(9);
    for (int i = 0; i < 5; ++i) step_any(*a, i);
    auto b = a->clone();
    EXPECT_EQ(b->max_episode_steps(), 50);
    EXPECT_EQ(b->elapsed_steps(), 5);
    for (int i = 5; i < 20; ++i) {
      const StepResult ra = step_any(*a, i);
      const StepResult rb = step_any(*b, i);
      EXPECT_EQ(ra.reward, rb.reward);
      ASSERT_TRUE(std::equal(a->state().begin(), a->state().end(), b->state().begin()));
      if (ra.done()) break;
    }
  }
}

TEST(Envs, SpacesAndPositionIndices) {
  auto acrobot = make("Acrobot-v1");
  EXPECT_EQ(acrobot->observation_dim(), 6);
  EXPECT_EQ(acrobot->num_actions(), 3);
  EXPECT_EQ(acrobot->action_dim(), 0);
  EXPECT_THAT(acrobot->position_indices(), ::testing::ElementsAre(0, 1, 2, 3));
  EXPECT_EQ(acrobot->observation_high()[4],
            static_cast<double>(static_cast<float>(4 * std::numbers::pi)));
  auto cartpole = make("CartPole-v1");
  EXPECT_THAT(cartpole->position_indices(), ::testing::ElementsAre(0, 2));
  EXPECT_TRUE(std::isinf(cartpole->observation_high()[1]));
  auto mcc = make("MountainCarContinuous-v0");
  EXPECT_EQ(mcc->action_type(), ActionType::kContinuous);
  EXPECT_EQ(mcc->action_dim(), 1);
  EXPECT_THAT(mcc->action_low(), ::testing::ElementsAre(-1.0));
  EXPECT_THAT(mcc->position_indices(), ::testing::ElementsAre(0));
  auto pendulum = make("Pendulum-v1");
  EXPECT_THAT(pendulum->action_high(), ::testing::ElementsAre(2.0));
  EXPECT_THAT(pendulum->position_indices(), ::testing::ElementsAre(0, 1));
  EXPECT_THAT(make("MountainCar-v0")->position_indices(), ::testing::ElementsAre(0));
}

}  // namespace
}  // namespace spsarl::env

namespace spsarl::env {
namespace {

// The inline step compiled here (with the default vectorizer settings) and the out-of-line
// copy reached through the vtable must agree bit for bit: guards the float32 rounding against
// the GCC SLP hazard described in tests/data/README.md.
template <class E>
void expect_inline_matches_virtual() {
  E direct;
  std::unique_ptr<Env> virt = make(E::kId);
  std::uint64_t seed = 0;
  direct.reset(seed);
  virt->reset(seed);
  for (int i = 0; i < 20000; ++i) {
    StepResult a;
    StepResult b;
    if constexpr (requires { direct.step_value(0.0f); }) {
      const float u = static_cast<float>((i % 7) * 0.37 - 1.1);
      a = direct.step_value(u);
      const std::array<double, 1> action = {static_cast<double>(u)};
      b = virt->step(action);
    } else {
      a = direct.step((i * 5 + 1) % E::kNumActions);
      b = virt->step((i * 5 + 1) % E::kNumActions);
    }
    ASSERT_EQ(a.reward, b.reward);
    ASSERT_EQ(a.done(), b.done());
    ASSERT_TRUE(std::equal(direct.observation().begin(), direct.observation().end(),
                           virt->observation().begin()));
    ASSERT_TRUE(std::equal(direct.state().begin(), direct.state().end(), virt->state().begin()));
    for (double o : direct.observation()) {
      ASSERT_EQ(o, static_cast<double>(static_cast<float>(o)));
    }
    if (a.done()) {
      direct.reset(++seed);
      virt->reset(seed);
    }
  }
}

TEST(Envs, InlineStepMatchesVirtualStep) {
  expect_inline_matches_virtual<Acrobot>();
  expect_inline_matches_virtual<MountainCar>();
  expect_inline_matches_virtual<MountainCarContinuous>();
  expect_inline_matches_virtual<CartPole>();
  expect_inline_matches_virtual<Pendulum>();
}

}  // namespace
}  // namespace spsarl::env
