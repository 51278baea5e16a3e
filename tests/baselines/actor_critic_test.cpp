// The actor-critic update: gradients against finite differences, terminal handling, and learning
// on a two-armed bandit (softmax) and a one-step continuous bandit (Gaussian).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "spsarl/baselines/actor_critic.hpp"
#include "spsarl/policy/head.hpp"

namespace spsarl::baselines {
namespace {

ActorCriticOptions softmax_options(int n_features) {
  return {.kind = ActorKind::kSoftmax, .n_actions = 2, .n_features = n_features, .discount = 0.99,
          .actor = {.learning_rate = 1e-2}, .critic = {.learning_rate = 1e-2}};
}

TEST(ActorCritic, TdErrorAtTerminalTruncatedAndNormalSteps) {
  Eigen::VectorXd h = Eigen::VectorXd::Constant(1, 1.0), h2 = Eigen::VectorXd::Constant(1, 2.0);
  for (bool bootstrap_terminal : {false, true}) {
    for (bool terminated : {false, true}) {
      ActorCriticOptions o = softmax_options(1);
      o.bootstrap_terminal = bootstrap_terminal;
      LinearActorCritic ac(o);
      ac.critic()[0] = 0.5;  // V(h) = 0.5, V(h') = 1
      rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest});
      (void)ac.act(h, s);
      const double delta = ac.update(-1.0, terminated, h2);
      // Truncation is the caller's "not terminated": it bootstraps like a normal step.
      const bool bootstrap = !terminated || bootstrap_terminal;
      EXPECT_DOUBLE_EQ(delta, -1.0 + (bootstrap ? 0.99 * 1.0 : 0.0) - 0.5);
    }
  }
}

// ∂/∂y of δ log π(a|y) + β H(y), by central differences.
TEST(ActorCritic, GradientsMatchFiniteDifferences) {
  const double delta = 0.7, beta = 0.3;
  {  // softmax, 3 actions, feature h = 1 so y = W[:, 0]
    ActorCriticOptions o{.kind = ActorKind::kSoftmax, .n_actions = 3, .n_features = 1, .entropy_bonus = beta, .actor = {}, .critic = {}};
    LinearActorCritic ac(o);
    ac.actor() << 0.3, -0.2, 0.5;
    const Eigen::VectorXd h = Eigen::VectorXd::Ones(1);
    rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest});
    const int a = ac.act(h, s);
    // Make δ = 0.7 exactly: V(h) = 0, V(h') = 0, r = 0.7, terminal.
    const Eigen::VectorXd y = ac.actor().col(0);
    (void)ac.update(delta, true, h);
    auto objective = [&](const Eigen::VectorXd& yy) {
      Eigen::VectorXd p(3);
      policy::softmax_probabilities({yy.data(), 3}, {p.data(), 3});
      double H = 0;
      for (int j = 0; j < 3; ++j) H -= p[j] * std::log(p[j]);
      return delta * std::log(p[a]) + beta * H;
    };
    for (int j = 0; j < 3; ++j) {
      Eigen::VectorXd yp = y, ym = y;
      yp[j] += 1e-6;
      ym[j] -= 1e-6;
      EXPECT_NEAR(ac.objective_gradient()[j], (objective(yp) - objective(ym)) / 2e-6, 1e-7);
    }
  }
  {  // Gaussian, 1 dimension
    ActorCriticOptions o{.kind = ActorKind::kGaussian, .n_actions = 1, .n_features = 1, .entropy_bonus = beta, .actor = {}, .critic = {}};
    LinearActorCritic ac(o);
    ac.actor() << 0.2, -0.4;  // μ, pre-softplus σ
    const Eigen::VectorXd h = Eigen::VectorXd::Ones(1);
    rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest});
    const double lo[1] = {-10}, hi[1] = {10};
    double act[1];
    ac.act(h, lo, hi, s, act);
    const double x = act[0];  // inside the bounds: the unclipped sample
    const Eigen::VectorXd y = ac.actor().col(0);
    (void)ac.update(delta, true, h);
    auto objective = [&](const Eigen::VectorXd& yy) {
      const double sd = policy::softplus(yy[1]) + kMinSd;
      const double logp = -std::log(sd) - 0.5 * std::pow((x - yy[0]) / sd, 2) - 0.5 * std::log(2 * std::numbers::pi);
      return delta * logp + beta * (std::log(sd) + 0.5 * std::log(2 * std::numbers::pi * std::numbers::e));
    };
    for (int j = 0; j < 2; ++j) {
      Eigen::VectorXd yp = y, ym = y;
      yp[j] += 1e-6;
      ym[j] -= 1e-6;
      EXPECT_NEAR(ac.objective_gradient()[j], (objective(yp) - objective(ym)) / 2e-6, 1e-7);
    }
  }
}

TEST(ActorCritic, ReturnRisesOnTwoArmedBandit) {
  // One-step episodes, constant feature; arm 1 pays 1, arm 0 pays 0 (plus noise).
  ActorCriticOptions o = softmax_options(1);
  o.actor.learning_rate = 1e-3;  // Table 1's rate: slow enough to see the start
  LinearActorCritic ac(o);
  const Eigen::VectorXd h = Eigen::VectorXd::Ones(1);
  auto mean_reward = [&](int from, int n) {
    double sum = 0;
    for (int i = from; i < from + n; ++i) {
      rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest, .iteration = static_cast<std::uint64_t>(i)});
      const int a = ac.act(h, s);
      const double r = (a == 1 ? 1.0 : 0.0) + 0.1 * s.normal();
      (void)ac.update(r, true, h);
      sum += a == 1 ? 1.0 : 0.0;
    }
    return sum / n;
  };
  const double early = mean_reward(0, 100);
  (void)mean_reward(100, 10000);
  const double late = mean_reward(10100, 500);
  EXPECT_LT(early, 0.7);
  EXPECT_GT(late, 0.95);
  EXPECT_NEAR(ac.critic()[0], 1.0, 0.15);  // V ≈ the expected reward of the (near-greedy) policy
}

TEST(ActorCritic, GaussianMeanMovesToTheBestAction) {
  // Reward −(a − 0.5)²: the mean must approach 0.5 from 0 (zero-initialised readouts).
  ActorCriticOptions o{.kind = ActorKind::kGaussian, .n_actions = 1, .n_features = 1, .discount = 0.99,
                       .entropy_bonus = 0.0, .actor = {.learning_rate = 1e-2}, .critic = {.learning_rate = 1e-2}};
  LinearActorCritic ac(o);
  const Eigen::VectorXd h = Eigen::VectorXd::Ones(1);
  const double lo[1] = {-1}, hi[1] = {1};
  double act[1];
  for (int i = 0; i < 5000; ++i) {
    rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest, .iteration = static_cast<std::uint64_t>(i)});
    ac.act(h, lo, hi, s, act);
    (void)ac.update(-(act[0] - 0.5) * (act[0] - 0.5), true, h);
  }
  EXPECT_NEAR(ac.actor()(0, 0), 0.5, 0.1);
}

// The entropy of the clipped Gaussian against numerical integration of its interior plus its two
// atoms, its derivatives against central differences, and its limits.
TEST(ActorCritic, ClippedGaussianEntropyValueAndDerivatives) {
  auto reference = [](double mu, double sd, double lo, double hi) {
    auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
    const double p_lo = cdf((lo - mu) / sd), p_hi = 1.0 - cdf((hi - mu) / sd);
    double h = 0.0;
    if (p_lo > 0) h -= p_lo * std::log(p_lo);
    if (p_hi > 0) h -= p_hi * std::log(p_hi);
    const int n = 200000;  // midpoint rule on [lo, hi]
    const double dx = (hi - lo) / n;
    for (int i = 0; i < n; ++i) {
      const double x = lo + (i + 0.5) * dx, z = (x - mu) / sd;
      const double f = std::exp(-0.5 * z * z) / (sd * std::sqrt(2 * std::numbers::pi));
      h -= f * std::log(f) * dx;
    }
    return h;
  };
  for (const auto& [mu, sd] : {std::pair{0.0, 0.3}, {0.0, 1.0}, {0.4, 2.0}, {-1.5, 0.7}, {2.5, 5.0}, {0.0, 40.0}}) {
    const ClippedEntropy e = clipped_gaussian_entropy(mu, sd, -1.0, 1.0);
    EXPECT_NEAR(e.value, reference(mu, sd, -1.0, 1.0), 1e-6) << mu << " " << sd;
    const double h = 1e-6;
    const double fd_mu = (clipped_gaussian_entropy(mu + h, sd, -1, 1).value - clipped_gaussian_entropy(mu - h, sd, -1, 1).value) / (2 * h);
    const double fd_sd = (clipped_gaussian_entropy(mu, sd + h, -1, 1).value - clipped_gaussian_entropy(mu, sd - h, -1, 1).value) / (2 * h);
    EXPECT_NEAR(e.d_mu, fd_mu, 1e-7) << mu << " " << sd;
    EXPECT_NEAR(e.d_sd, fd_sd, 1e-7) << mu << " " << sd;
  }
  // Far bounds: the Gaussian's entropy and 1/σ; huge σ: two atoms of ½ (log 2), σ pushed down.
  const ClippedEntropy wide = clipped_gaussian_entropy(0.1, 0.5, -100.0, 100.0);
  EXPECT_NEAR(wide.value, std::log(0.5) + 0.5 * std::log(2 * std::numbers::pi * std::numbers::e), 1e-12);
  EXPECT_NEAR(wide.d_sd, 1.0 / 0.5, 1e-12);
  EXPECT_NEAR(wide.d_mu, 0.0, 1e-12);
  const ClippedEntropy huge = clipped_gaussian_entropy(0.0, 1e3, -1.0, 1.0);
  EXPECT_NEAR(huge.value, std::log(2.0), 1e-2);
  EXPECT_LT(huge.d_sd, 0.0);
  // Far outside the bounds (Φ underflows): finite.
  const ClippedEntropy out = clipped_gaussian_entropy(80.0, 1.0, -1.0, 1.0);
  EXPECT_TRUE(std::isfinite(out.value) && std::isfinite(out.d_mu) && std::isfinite(out.d_sd));
}

// With the entropy bonus alone (δ = 0), the unclipped entropy grows σ without limit, the clipped
// one holds it near the bound width: the MountainCarContinuous failure in miniature.
TEST(ActorCritic, EntropyBonusKeepsSigmaBoundedOnlyWhenClipped) {
  for (const GaussianEntropy kind : {GaussianEntropy::kUnclipped, GaussianEntropy::kClipped}) {
    ActorCriticOptions o{.kind = ActorKind::kGaussian, .n_actions = 1, .n_features = 1, .discount = 0.99,
                         .entropy_bonus = 0.1, .gaussian_entropy = kind, .actor = {.learning_rate = 1e-2},
                         .critic = {.learning_rate = 1e-2}};
    LinearActorCritic ac(o);
    const Eigen::VectorXd h = Eigen::VectorXd::Ones(1);
    const double lo[1] = {-1}, hi[1] = {1};
    double act[1];
    for (int i = 0; i < 20000; ++i) {
      rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest, .iteration = static_cast<std::uint64_t>(i)});
      ac.act(h, lo, hi, s, act);
      (void)ac.update(0.0, true, h);  // r = 0 and V ≡ 0: δ = 0
    }
    const double sd = policy::softplus(ac.actor()(1, 0)) + kMinSd;
    if (kind == GaussianEntropy::kUnclipped) EXPECT_GT(sd, 100.0);
    else EXPECT_LT(sd, 4.0);
  }
}

}  // namespace
}  // namespace spsarl::baselines
