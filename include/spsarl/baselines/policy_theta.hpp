// A logged θ of any method as the ESN θ [W_s, W_h, W_a] its policy acts with, so that one
// rollout (policy::run_episode with the config's head) evaluates SPSA and baseline runs alike.
//   SPSA:          W_s, W_h, W_a                   → itself
//   Q, SARSA:      W_s, W_h, W_q                   → W_a = W_q (the greedy head on Q(h, ·))
//   actor-critic:  W_s, W_h, W_logits, W_v         → W_a = W_logits (the critic is dropped)
//                  W_s, W_h, W_mu, W_sd, W_v       → W_a = [W_mu; W_sd] (means first, as head.hpp)
#pragma once

#include <Eigen/Core>

#include "spsarl/optim/blocks.hpp"

namespace spsarl::baselines {

/// Writes the ESN θ of `theta` (laid out by `layout`, one of the layouts above) into `out`,
/// which `esn` (policy::esn_layout of the run's ESN) lays out. Throws std::invalid_argument
/// naming the blocks when the layout is none of those or its shapes do not match `esn`.
void esn_policy_theta(const optim::BlockLayout& layout, const Eigen::VectorXd& theta, const optim::BlockLayout& esn,
                      Eigen::VectorXd& out);

}  // namespace spsarl::baselines
