// Uses the numeric core alone (spsarl::policy and the layers below it): a built-in environment
// and a registered 15-dimensional one, each rolled out by an ESN policy; prints the returns
// (twice, which must agree). It includes the core's umbrella headers, so an installed umbrella
// that names a header the package does not install fails here.
#include <cstdio>
#include <memory>

#include "spsarl/core.hpp"
#include "spsarl/env.hpp"
#include "spsarl/optim.hpp"
#include "spsarl/policy.hpp"
#include "spsarl/rng.hpp"
#include "spsarl/version.hpp"

namespace {

// A walker pushed left or right, observed with 14 copies of its position and its velocity.
class Walker final : public spsarl::env::CustomEnv {
 public:
  static spsarl::env::EnvSpec spec() {
    spsarl::env::EnvSpec s;
    s.id = "Walker15-v0";
    s.observation_low.assign(15, -1.0);
    s.observation_high.assign(15, 1.0);
    for (int i = 0; i < 14; ++i) s.position_indices.push_back(i);
    s.num_actions = 2;
    s.state_dim = 2;
    s.max_episode_steps = 100;
    return s;
  }
  Walker(const spsarl::env::EnvSpec& s, const spsarl::env::Options& o) : CustomEnv(s, o) {}
  std::unique_ptr<Env> clone() const override { return std::make_unique<Walker>(*this); }

 protected:
  void reset_state(spsarl::rng::Stream& rng, std::span<double> state) override { state[0] = rng.uniform(-0.5, 0.5); }
  spsarl::env::Transition transition(std::span<double> state, int action, spsarl::rng::Stream&) override {
    state[1] = action == 0 ? -0.05 : 0.05;
    state[0] += state[1];
    return {.reward = state[0] > 0.9 ? 1.0 : 0.0, .terminated = state[0] > 0.9 || state[0] < -0.9};
  }
  void observe(std::span<const double> state, std::span<double> obs, spsarl::rng::Stream&) override {
    for (int i = 0; i < 14; ++i) obs[static_cast<std::size_t>(i)] = state[0];
    obs[14] = state[1] * 20.0;
  }
};

double episode(const char* id, std::uint64_t seed) {
  using namespace spsarl;
  const std::unique_ptr<env::Env> e = env::make(id);
  const env::ObservationFilter filter(*e, env::ObservationMode::kPositions);
  policy::Policy p(policy::esn_config_for(*e, filter, policy::HeadKind::kGreedy), policy::HeadKind::kGreedy);
  const Eigen::VectorXd theta = policy::policy_initial_theta(p.config(), seed);
  rng::Stream actions(rng::Key{.run_seed = seed, .purpose = rng::Purpose::kAction});
  const policy::EpisodeResult r =
      policy::run_episode(*e, filter, p, {theta.data(), static_cast<std::size_t>(theta.size())}, seed, actions);
  std::printf("%s: inputs %d, return %.17g in %d steps\n", id, p.config().n_inputs, r.total_reward, r.steps);
  return r.total_reward;
}

}  // namespace

int main() {
  std::printf("spsarl %s\n", spsarl::kVersion);
  spsarl::env::register_env<Walker>(Walker::spec());
  const double a = episode("MountainCar-v0", 3), b = episode("Walker15-v0", 3);
  const bool same = a == episode("MountainCar-v0", 3) && b == episode("Walker15-v0", 3);
  std::printf("%s\n", same ? "reproducible" : "NOT reproducible");
  return same ? 0 : 1;
}
