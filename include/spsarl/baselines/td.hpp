// The update math of the TD baselines (experiments/METHOD.md#q-learning-and-sarsa), over plain
// feature vectors so it can be tested on small MDPs with one-hot features and reused unchanged
// by the ESN loop (td_algorithm.hpp), where the features are the reservoir state h_t.
//
// Q(h, a) = W_q[a, :] · h, a linear readout of n_actions × n_features. Semi-gradient TD(0):
//   δ = target − Q(h, a),  W_q[a, :] += lr · δ · hᵀ   (lr / (1 + ‖h‖²) with normalized_step)
// with target r (terminated), r + γ max_a' Q(h', a') (Q-learning) or r + γ Q(h', a') for the
// next action actually taken (SARSA). A time-limit truncation is not terminal: it bootstraps.
// A readout bias is a constant last feature (h = [h_reservoir; 1], esn_task.hpp): its column of
// W_q is b, learnt by the same rule.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>

#include "spsarl/rng/keyed.hpp"

namespace spsarl::baselines {

enum class TdRule { kQLearning, kSarsa };

/// How a transition ended, for the TD target.
enum class StepEnd {
  kNormal,      ///< the episode goes on: bootstrap on the next state
  kTruncated,   ///< the time limit cut the episode: the state is not terminal, bootstrap
  kTerminated,  ///< the environment's terminal state: its value is 0
};

/// r + γ · next_value, or r alone when `end` is kTerminated.
[[nodiscard]] constexpr double td_target(double reward, double next_value, double discount,
                                         StepEnd end) noexcept {
  return end == StepEnd::kTerminated ? reward : reward + discount * next_value;
}

/// The ε of iteration k: linear from `start` (k = 0) to `end` (k = decay_iterations), then
/// constant at `end`. decay_iterations = 0 gives `end` throughout.
[[nodiscard]] double epsilon_at(std::int64_t k, double start, double end,
                                std::int64_t decay_iterations) noexcept;

/// ε-greedy over q: one stream.uniform(); below ε, a uniform action (one stream.below(n)),
/// otherwise the greedy one (ties to the lowest index, as the greedy head).
[[nodiscard]] int epsilon_greedy(std::span<const double> q, double epsilon, rng::Stream& stream) noexcept;

/// A linear Q readout trained by semi-gradient TD(0), one episode at a time:
/// `start` at the first state, then `observe` per transition. Holds its own copies of the
/// current features, so the caller may overwrite its buffers; allocates nothing after
/// construction.
class LinearTd {
 public:
  /// `normalized_step`: the step is learning_rate / (1 + ‖h‖²) (normalised LMS), which keeps the
  /// update's change of Q(h, a) below lr · δ whatever the scale of the features.
  LinearTd(TdRule rule, int n_actions, int n_features, double discount, double learning_rate,
           bool normalized_step = false);

  [[nodiscard]] TdRule rule() const noexcept { return rule_; }
  [[nodiscard]] Eigen::MatrixXd& weights() noexcept { return w_; }
  [[nodiscard]] const Eigen::MatrixXd& weights() const noexcept { return w_; }

  /// Starts an episode in state features `h`; returns the ε-greedy first action.
  int start(const Eigen::Ref<const Eigen::VectorXd>& h, double epsilon, rng::Stream& stream) noexcept;

  /// The transition (h, a) → (r, h') with `end`: picks the ε-greedy next action a' at h' (not
  /// for kTerminated, where h' is ignored and no number is drawn), updates W_q[a, :] on the TD
  /// error of `rule()`, and moves to (h', a'). Returns a' (−1 after kTerminated). Q(h', ·) is
  /// taken before the update, Q(h, a) too: the textbook order.
  int observe(double reward, StepEnd end, const Eigen::Ref<const Eigen::VectorXd>& h_next,
              double epsilon, rng::Stream& stream) noexcept;

  /// The TD error of the last observe.
  [[nodiscard]] double last_td_error() const noexcept { return delta_; }
  /// Q(h, ·) of the current state (after start/observe).
  [[nodiscard]] std::span<const double> current_q() const noexcept {
    return {q_.data(), static_cast<std::size_t>(q_.size())};
  }

 private:
  TdRule rule_;
  double discount_, lr_;
  bool normalized_;
  Eigen::MatrixXd w_;       // n_actions × n_features
  Eigen::VectorXd h_, q_;   // current features and Q(h, ·)
  Eigen::VectorXd q_next_;  // Q(h', ·)
  int a_ = 0;
  double delta_ = 0.0;
};

}  // namespace spsarl::baselines
