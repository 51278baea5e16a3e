// Tests of the MuJoCo locomotion tasks (spsarl/mujoco/locomotion.hpp): the spaces and the
// observation layout, the reward terms on hand-set states, termination, the seed-keyed reset,
// no allocation per step, and one fixed trajectory per task whose bits are committed here.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "../support/counting_new.hpp"
#include "spsarl/env/registry.hpp"
#include "mujoco/locomotion_env.hpp"
#include "spsarl/mujoco/locomotion.hpp"

namespace spsarl::mujoco {
namespace {

std::unique_ptr<env::Env> make_task(const std::string& id, env::Options options = {}) {
  register_locomotion_envs();
  return env::make(id, std::move(options));
}

std::vector<double> copy(std::span<const double> s) { return {s.begin(), s.end()}; }

struct Layout {
  const char* id;
  int nq, nv, excluded, actions;
  double bound;  // the action box is [−bound, bound]
  int extra;     // observation components after qpos and qvel
};
// Gymnasium v4's spaces: nq, nv, the positions left out, the action dimension and bound, and
// Humanoid's 14 bodies' cinert (10 each), cvel (6), qfrc_actuator (nv) and cfrc_ext (6).
constexpr Layout kLayouts[] = {
    {"Swimmer-v4", 5, 5, 2, 2, 1.0, 0},
    {"Hopper-v4", 6, 6, 1, 3, 1.0, 0},
    {"HalfCheetah-v4", 9, 9, 1, 6, 1.0, 0},
    {"Walker2d-v4", 9, 9, 1, 6, 1.0, 0},
    {"Ant-v4", 15, 14, 2, 8, 1.0, 0},
    {"Humanoid-v4", 24, 23, 2, 17, static_cast<float>(0.4), 14 * 10 + 14 * 6 + 23 + 14 * 6},
};

TEST(Locomotion, SpacesAndObservationLayout) {
  for (const Layout& l : kLayouts) {
    const auto e = make_task(l.id);
    SCOPED_TRACE(l.id);
    EXPECT_EQ(e->observation_dim(), l.nq - l.excluded + l.nv + l.extra);
    EXPECT_EQ(e->action_dim(), l.actions);
    EXPECT_EQ(e->max_episode_steps(), 1000);
    for (int a = 0; a < l.actions; ++a) {
      EXPECT_EQ(e->action_low()[static_cast<std::size_t>(a)], -l.bound);
      EXPECT_EQ(e->action_high()[static_cast<std::size_t>(a)], l.bound);
    }
    ASSERT_EQ(e->position_indices().size(), static_cast<std::size_t>(l.nq - l.excluded));
    EXPECT_EQ(e->state().size(), static_cast<std::size_t>(l.nq + l.nv));
    // The observation is qpos without the excluded x (and y), then qvel.
    e->reset(3);
    const std::vector<double> s = copy(e->state()), o = copy(e->observation());
    for (int i = 0; i < l.nq - l.excluded; ++i) EXPECT_EQ(o[static_cast<std::size_t>(i)], s[static_cast<std::size_t>(l.excluded + i)]);
    for (int i = 0; i < l.nv; ++i)
      EXPECT_EQ(o[static_cast<std::size_t>(l.nq - l.excluded + i)], s[static_cast<std::size_t>(l.nq + i)]);
  }
}

TEST(Locomotion, HopperAndWalkerClipTheObservedVelocities) {
  for (const char* id : {"Hopper-v4", "Walker2d-v4"}) {
    const auto e = make_task(id);
    e->reset(1);
    std::vector<double> s = copy(e->state());
    const std::size_t nq = s.size() / 2;
    s[nq] = 25.0, s[nq + 1] = -13.0;  // qvel[0], qvel[1]
    e->set_state(s);
    EXPECT_EQ(e->observation()[nq - 1], 10.0) << id;
    EXPECT_EQ(e->observation()[nq], -10.0) << id;
    EXPECT_EQ(e->state()[nq], 25.0) << id;  // the state itself is not clipped
  }
}

// With forward_reward_weight = 0 the reward is the healthy reward minus the control cost, both
// known exactly; the control cost is of the action as given, beyond the bounds too, while the
// simulator clamps its controls (the same trajectory as the action at the bound).
TEST(Locomotion, RewardTermsOnHandSetStates) {
  const std::vector<double> inside = {0.5, -0.25, 1.0}, beyond = {3.0, -0.25, 1.0}, at_bound = {1.0, -0.25, 1.0};
  // Separate instances from the same reset seed: set_state, like Gymnasium's, sets qpos and qvel
  // only, and MuJoCo's solver warm start from an earlier step would change the last bits.
  const env::Options weightless{.params = {{"forward_reward_weight", 0.0}}};
  const auto hopper = make_task("Hopper-v4", weightless), clamped = make_task("Hopper-v4", weightless);
  hopper->reset(2);
  EXPECT_EQ(hopper->step(inside).reward, 1.0 - 1e-3 * (0.25 + 0.0625 + 1.0));
  hopper->reset(2);
  EXPECT_EQ(hopper->step(beyond).reward, 1.0 - 1e-3 * (9.0 + 0.0625 + 1.0));
  clamped->reset(2);
  (void)clamped->step(at_bound);
  EXPECT_EQ(copy(clamped->state()), copy(hopper->state()));

  const auto swimmer = make_task("Swimmer-v4", {.params = {{"forward_reward_weight", 0.0}}});
  swimmer->reset(2);
  EXPECT_EQ(swimmer->step(std::vector<double>{0.5, -1.0}).reward, -(1e-4 * (0.25 + 1.0)));

  // The forward term: weight × (x after − x before) / dt, dt = timestep × frame skip.
  struct Forward {
    const char* id;
    double dt, healthy;
    double ctrl_weight;
  };
  for (const Forward& f : {Forward{"Swimmer-v4", 0.01 * 4, 0.0, 1e-4}, Forward{"Hopper-v4", 0.002 * 4, 1.0, 1e-3},
                           Forward{"HalfCheetah-v4", 0.01 * 5, 0.0, 0.1}, Forward{"Walker2d-v4", 0.002 * 4, 1.0, 1e-3}}) {
    const auto e = make_task(f.id, {.params = {{"forward_reward_weight", 2.0}}});
    e->reset(5);
    const double x0 = e->state()[0];
    const std::vector<double> a(static_cast<std::size_t>(e->action_dim()), 0.5);
    const double r = e->step(a).reward;
    const double x1 = e->state()[0];
    double squares = 0;
    for (double v : a) squares += v * v;
    EXPECT_EQ(r, (2.0 * ((x1 - x0) / f.dt) + f.healthy) - f.ctrl_weight * squares) << f.id;
    EXPECT_NE(x1, x0) << f.id;
  }
}

// Ant's forward term is the torso frame's x velocity (no weight in v4), Humanoid's 1.25 × the
// centre of mass's; with the control cost weighted 0 the rest is the healthy reward.
TEST(Locomotion, AntAndHumanoidForwardTerms) {
  const auto ant = make_task("Ant-v4", {.params = {{"ctrl_cost_weight", 0.0}}});
  ant->reset(3);
  const auto& ant_env = dynamic_cast<const detail::LocomotionEnv&>(*ant);
  const int torso = 1;  // the first body after the world
  const double x0 = ant_env.data().xpos[3 * torso];
  const env::StepResult r = ant->step(std::vector<double>(8, 0.2));
  EXPECT_EQ(r.reward, (ant_env.data().xpos[3 * torso] - x0) / (0.01 * 5) + 1.0);

  const auto human = make_task("Humanoid-v4", {.params = {{"ctrl_cost_weight", 0.0}}});
  human->reset(3);
  const auto& h = dynamic_cast<const detail::LocomotionEnv&>(*human);
  auto mass_center_x = [&] {
    const mjModel* m = h.model();
    double num = 0, mass = 0;
    for (int b = 0; b < m->nbody; ++b) num += m->body_mass[b] * h.data().xipos[3 * b];
    for (int b = 0; b < m->nbody; ++b) mass += m->body_mass[b];
    return num / mass;
  };
  const double c0 = mass_center_x();
  const env::StepResult rh = human->step(std::vector<double>(17, 0.1));
  EXPECT_EQ(rh.reward, 1.25 * ((mass_center_x() - c0) / (0.003 * 5)) + 5.0);
}

TEST(Locomotion, UnhealthyStatesTerminate) {
  const std::vector<double> zero(3, 0.0);
  const auto hopper = make_task("Hopper-v4");
  hopper->reset(0);
  std::vector<double> s = copy(hopper->state());
  s[1] = 0.5;  // z below 0.7
  hopper->set_state(s);
  env::StepResult r = hopper->step(zero);
  EXPECT_TRUE(r.terminated);
  EXPECT_FALSE(r.truncated);
  // terminate_when_unhealthy = 0: the episode goes on, and the healthy reward is not paid.
  const auto lenient = make_task("Hopper-v4", {.params = {{"terminate_when_unhealthy", 0.0}, {"forward_reward_weight", 0.0}}});
  lenient->reset(0);
  lenient->set_state(s);
  r = lenient->step(zero);
  EXPECT_FALSE(r.terminated);
  EXPECT_EQ(r.reward, 0.0);
  // Hopper's state range: |qvel| above 100.
  hopper->reset(0);
  s = copy(hopper->state());
  s[6 + 3] = 150.0;
  hopper->set_state(s);
  EXPECT_TRUE(hopper->step(zero).terminated);

  const auto walker = make_task("Walker2d-v4");
  walker->reset(0);
  s = copy(walker->state());
  s[2] = 1.5;  // the torso angle beyond 1
  walker->set_state(s);
  EXPECT_TRUE(walker->step(std::vector<double>(6, 0.0)).terminated);
  // A healthy start does not terminate; Swimmer and HalfCheetah never do.
  walker->reset(0);
  EXPECT_FALSE(walker->step(std::vector<double>(6, 0.0)).terminated);
  // Ant: z = qpos[2] above 1; Humanoid: below 1.
  const auto ant = make_task("Ant-v4");
  ant->reset(0);
  s = copy(ant->state());
  s[2] = 1.5;
  ant->set_state(s);
  EXPECT_TRUE(ant->step(std::vector<double>(8, 0.0)).terminated);
  const auto human = make_task("Humanoid-v4");
  human->reset(0);
  s = copy(human->state());
  s[2] = 0.6;
  human->set_state(s);
  EXPECT_TRUE(human->step(std::vector<double>(17, 0.0)).terminated);
  // Ant's use_contact_forces = 1 would change the observation size: refused, with the reason.
  EXPECT_THROW((void)make_task("Ant-v4", {.params = {{"use_contact_forces", 1.0}}}), std::invalid_argument);
}

TEST(Locomotion, ResetIsKeyedByTheSeedWithinTheNoiseScale) {
  for (const Layout& l : kLayouts) {
    SCOPED_TRACE(l.id);
    const auto a = make_task(l.id), b = make_task(l.id);
    const std::vector<double> s7 = copy(a->reset(7)), s7b = copy(b->reset(7)), s8 = copy(b->reset(8));
    EXPECT_EQ(s7, s7b);
    EXPECT_NE(s7, s8);
  }
  // Hopper: qpos0 + U(−0.005, 0.005), qvel U(−0.005, 0.005); qpos0 is (0, 1.25, 0, 0, 0, 0).
  const auto hopper = make_task("Hopper-v4");
  hopper->reset(11);
  const std::vector<double> qpos0 = {0, 1.25, 0, 0, 0, 0};
  for (std::size_t i = 0; i < 12; ++i) {
    const double base = i < 6 ? qpos0[i] : 0.0;
    EXPECT_LE(std::abs(hopper->state()[i] - base), 0.005) << i;
  }
  // reset_noise_scale is a parameter.
  const auto still = make_task("Hopper-v4", {.params = {{"reset_noise_scale", 0.0}}});
  still->reset(11);
  for (std::size_t i = 0; i < 12; ++i) EXPECT_EQ(still->state()[i], i < 6 ? qpos0[i] : 0.0) << i;
}

TEST(Locomotion, NoAllocationPerStep) {
  for (const Layout& l : kLayouts) {
    const auto e = make_task(l.id);
    e->reset(4);
    const std::vector<double> a(static_cast<std::size_t>(l.actions), 0.3);
    (void)e->step(a);
    const long before = spsarl::testing::allocation_count();
    for (int t = 0; t < 20; ++t) (void)e->step(a);
    EXPECT_EQ(spsarl::testing::allocation_count() - before, 0) << l.id;
  }
}

// 200 steps from reset seed 7 with actions sin(0.1 t + j), hashed over the bits of every
// observation and reward. The committed values are what Debian 12's MuJoCo 2.2.2 and glibc give;
// another value means this machine's simulator computes other bits, and runs made here would not
// match runs made elsewhere.
std::uint64_t trajectory_hash(env::Env& e) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  auto mix = [&](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    h = (h ^ b) * 0x100000001b3ull;
  };
  e.reset(7);
  std::vector<double> a(static_cast<std::size_t>(e.action_dim()));
  for (int t = 0; t < 200; ++t) {
    for (std::size_t j = 0; j < a.size(); ++j) a[j] = std::sin(0.1 * t + static_cast<double>(j));
    const env::StepResult r = e.step(a);
    mix(r.reward);
    for (double v : e.observation()) mix(v);
    if (r.done()) break;
  }
  return h;
}

TEST(Locomotion, FixedTrajectoriesKeepTheirBits) {
  struct Expected {
    const char* id;
    std::uint64_t hash;
  };
  const Expected expected[] = {
      {"Swimmer-v4", 0x1780bb33a73ca52aull},
      {"Hopper-v4", 0xbbdd20dfe7683f52ull},
      {"HalfCheetah-v4", 0xf966296305f91b57ull},
      {"Walker2d-v4", 0xfe424933d580f097ull},
      {"Ant-v4", 0x995df777d2e57df6ull},
      {"Humanoid-v4", 0xfab830c9e4ec5c79ull},
  };
  for (const Expected& x : expected) {
    const auto e = make_task(x.id);
    const std::uint64_t got = trajectory_hash(*e);
    EXPECT_EQ(got, x.hash) << x.id << ": this machine's MuJoCo " << mujoco_version()
                           << " (or its libm) computes other bits than Debian 12's MuJoCo 2.2.2; got 0x" << std::hex << got;
    const auto twin = e->clone();
    EXPECT_EQ(trajectory_hash(*twin), got) << x.id << ": a clone differs";
  }
}

TEST(Locomotion, RegistersOnceAndNamesItsIds) {
  register_locomotion_envs();
  register_locomotion_envs();  // a second call does nothing
  ASSERT_EQ(locomotion_ids().size(), 6u);
  for (const std::string_view id : locomotion_ids()) EXPECT_NO_THROW((void)env::make(std::string(id), {})) << id;
  EXPECT_THROW((void)make_task("Hopper-v4", {.params = {{"no_such_param", 1.0}}}), std::invalid_argument);
}

}  // namespace
}  // namespace spsarl::mujoco
