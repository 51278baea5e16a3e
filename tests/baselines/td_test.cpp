// TD targets, the ε schedule, and convergence of LinearTd on a chain MDP with one-hot features
// (tabular TD through the same code the ESN loop uses).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "spsarl/baselines/td.hpp"

namespace spsarl::baselines {
namespace {

TEST(TdTarget, TerminalTruncatedNormal) {
  EXPECT_DOUBLE_EQ(td_target(-1.0, 5.0, 0.9, StepEnd::kNormal), -1.0 + 0.9 * 5.0);
  EXPECT_DOUBLE_EQ(td_target(-1.0, 5.0, 0.9, StepEnd::kTruncated), -1.0 + 0.9 * 5.0);  // not terminal
  EXPECT_DOUBLE_EQ(td_target(-1.0, 5.0, 0.9, StepEnd::kTerminated), -1.0);            // V(terminal) = 0
}

TEST(TdTarget, LinearTdUsesTheRightTarget) {
  // One feature, two actions; W = [[1], [3]]: Q(h=1, ·) = (1, 3).
  Eigen::VectorXd h = Eigen::VectorXd::Ones(1), h2 = Eigen::VectorXd::Constant(1, 2.0);
  for (TdRule rule : {TdRule::kQLearning, TdRule::kSarsa}) {
    for (StepEnd end : {StepEnd::kNormal, StepEnd::kTruncated, StepEnd::kTerminated}) {
      LinearTd td(rule, 2, 1, 0.5, 0.1);
      td.weights() << 1.0, 3.0;
      rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest});
      ASSERT_EQ(td.start(h, 0.0, s), 1);  // greedy: action 1, Q = 3
      rng::Stream explore(rng::Key{.purpose = rng::Purpose::kTest, .iteration = 7});
      // ε = 1: the next action is uniform, so SARSA's target can differ from Q-learning's.
      const int a_next = td.observe(-1.0, end, h2, 1.0, explore);
      double next = 0.0;
      if (end != StepEnd::kTerminated) next = rule == TdRule::kQLearning ? 6.0 : (a_next == 0 ? 2.0 : 6.0);
      else EXPECT_EQ(a_next, -1);
      const double delta = -1.0 + (end == StepEnd::kTerminated ? 0.0 : 0.5 * next) - 3.0;
      EXPECT_DOUBLE_EQ(td.last_td_error(), delta);
      EXPECT_DOUBLE_EQ(td.weights()(1, 0), 3.0 + 0.1 * delta);  // only the taken action's row moves
      EXPECT_DOUBLE_EQ(td.weights()(0, 0), 1.0);
    }
  }
}

TEST(TdTarget, NormalizedStepDividesByOnePlusTheFeatureNorm) {
  // h = (1, 2): ‖h‖² = 5. Terminal reward 4 on Q = 0: δ = 4; the plain step moves W[a, :] by
  // lr δ hᵀ, the normalised one by lr δ hᵀ / (1 + 5), so Q(h, a) moves by lr δ ‖h‖² / 6 < lr δ.
  const Eigen::Vector2d h(1.0, 2.0);
  for (bool normalized : {false, true}) {
    LinearTd td(TdRule::kQLearning, 1, 2, 1.0, 0.1, normalized);
    rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest});
    (void)td.start(h, 0.0, s);
    (void)td.observe(4.0, StepEnd::kTerminated, Eigen::VectorXd::Zero(0), 0.0, s);
    const double step = normalized ? 0.1 / 6.0 : 0.1;
    EXPECT_DOUBLE_EQ(td.weights()(0, 0), step * 4.0 * 1.0);
    EXPECT_DOUBLE_EQ(td.weights()(0, 1), step * 4.0 * 2.0);
  }
}

TEST(Epsilon, LinearScheduleAndDraws) {
  EXPECT_DOUBLE_EQ(epsilon_at(0, 1.0, 0.05, 100), 1.0);
  EXPECT_DOUBLE_EQ(epsilon_at(50, 1.0, 0.0, 100), 0.5);
  EXPECT_DOUBLE_EQ(epsilon_at(100, 1.0, 0.05, 100), 0.05);
  EXPECT_DOUBLE_EQ(epsilon_at(5000, 1.0, 0.05, 100), 0.05);
  EXPECT_DOUBLE_EQ(epsilon_at(3, 1.0, 0.05, 0), 0.05);
  const std::vector<double> q = {0.0, 2.0, 1.0};
  rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest});
  for (int i = 0; i < 100; ++i) EXPECT_EQ(epsilon_greedy(q, 0.0, s), 1);
  std::vector<int> counts(3, 0);
  for (int i = 0; i < 30000; ++i) ++counts[static_cast<std::size_t>(epsilon_greedy(q, 1.0, s))];
  for (int c : counts) EXPECT_NEAR(c, 10000, 400);
}

// A chain of N states; action 1 moves right, action 0 left (state 0 stays). Reward −1 per step;
// reaching state N (the right end) terminates. Deterministic, so Q* is known in closed form:
// V*(s) = −Σ_{i<N−s} γ^i, Q*(s, right) = −1 + γ V*(s+1), Q*(s, left) = −1 + γ V*(max(s−1, 0)).
struct Chain {
  static constexpr int kN = 5;
  int s = 0;
  double step(int a, bool& terminal) {
    s = a == 1 ? s + 1 : std::max(s - 1, 0);
    terminal = s == kN;
    return -1.0;
  }
};

Eigen::VectorXd one_hot(int s, int n) {
  Eigen::VectorXd h = Eigen::VectorXd::Zero(n);
  h[s] = 1.0;
  return h;
}

// Trains with a fixed ε from a uniform start state for `episodes` episodes of at most `limit` steps.
LinearTd train_chain(TdRule rule, double gamma, double eps, int episodes, int limit, double lr0) {
  LinearTd td(rule, 2, Chain::kN, gamma, lr0);
  for (int e = 0; e < episodes; ++e) {
    rng::Stream s(rng::Key{.purpose = rng::Purpose::kTest, .iteration = static_cast<std::uint64_t>(e)});
    Chain chain{.s = static_cast<int>(s.below(Chain::kN))};
    int a = td.start(one_hot(chain.s, Chain::kN), eps, s);
    for (int t = 1;; ++t) {
      bool terminal = false;
      const double r = chain.step(a, terminal);
      const StepEnd end = terminal ? StepEnd::kTerminated : (t == limit ? StepEnd::kTruncated : StepEnd::kNormal);
      a = td.observe(r, end, one_hot(terminal ? 0 : chain.s, Chain::kN), eps, s);
      if (end != StepEnd::kNormal) break;
    }
  }
  return td;
}

TEST(QLearning, ConvergesToQStarOnAChain) {
  const double g = 0.9;
  // ε = 0.5 explores both actions in every state; Q-learning is off-policy, so it still finds Q*.
  // A short time limit (truncation) must not bias the values: it bootstraps.
  const LinearTd td = train_chain(TdRule::kQLearning, g, 0.5, 20000, 8, 0.05);
  auto v_star = [&](int s) { double v = 0; for (int i = 0; i < Chain::kN - s; ++i) v -= std::pow(g, i); return v; };
  for (int s = 0; s < Chain::kN; ++s) {
    const double right = -1.0 + (s + 1 == Chain::kN ? 0.0 : g * v_star(s + 1));
    const double left = -1.0 + g * v_star(std::max(s - 1, 0));
    // Constant step 0.05 on a deterministic MDP: the fixed point is exact, noise only from the
    // non-stationary targets; 1e-3 is well outside what remains after 20000 episodes.
    EXPECT_NEAR(td.weights()(1, s), right, 1e-3) << "state " << s;
    EXPECT_NEAR(td.weights()(0, s), left, 1e-3) << "state " << s;
  }
}

TEST(Sarsa, ConvergesToOnPolicyValuesOfFixedEpsilon) {
  // Under a fixed ε, SARSA converges to Q of the ε-greedy policy of its own greedy. On this chain
  // that greedy is "always right" (for ε ≤ 0.5), so Q^π solves the linear system
  //   Q(s, a) = −1 + γ Σ_a' π(a'|s') Q(s', a'),  π(right) = 1 − ε/2, π(left) = ε/2.
  const double g = 0.9, eps = 0.3;
  const LinearTd td = train_chain(TdRule::kSarsa, g, eps, 60000, 1000, 0.01);
  const int n = Chain::kN, m = 2 * n;  // index 2s + a
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd b = Eigen::VectorXd::Constant(m, -1.0);
  for (int s = 0; s < n; ++s)
    for (int a = 0; a < 2; ++a) {
      const int s2 = a == 1 ? s + 1 : std::max(s - 1, 0);
      if (s2 == n) continue;
      A(2 * s + a, 2 * s2 + 1) -= g * (1 - eps / 2);
      A(2 * s + a, 2 * s2 + 0) -= g * (eps / 2);
    }
  const Eigen::VectorXd q = A.partialPivLu().solve(b);
  for (int s = 0; s < n; ++s) {
    ASSERT_GT(td.weights()(1, s), td.weights()(0, s)) << "greedy is 'right' in state " << s;
    // Constant step 0.01 under a stochastic policy leaves noise of order √lr · sd(target) ≈ 0.05.
    EXPECT_NEAR(td.weights()(1, s), q[2 * s + 1], 0.1) << "state " << s;
    EXPECT_NEAR(td.weights()(0, s), q[2 * s + 0], 0.1) << "state " << s;
  }
}

}  // namespace
}  // namespace spsarl::baselines
