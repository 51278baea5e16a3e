// A logged θ of any method as the policy that acts with it: the ESN θ [W_s, W_h, W_a], and for a
// baseline the double readout it was trained and evaluated with (policy/linear_readout.hpp,
// EsnTask::evaluate), so that `spsarl evaluate` acts exactly as the run's own evaluation did.
//   SPSA:          W_s, W_h, W_a                          → itself, the ESN's float readout
//   Q, SARSA:      W_s, W_h, W_q [, b_q]                  → readout [W_q | b_q] (greedy on Q(h, ·))
//   actor-critic:  W_s, W_h, W_logits [, b_logits], W_v [, b_v]
//                                                         → readout [W_logits | b_logits]
//                  W_s, W_h, W_mu [, b_mu], W_sd [, b_sd], W_v [, b_v]
//                                                         → readout [W_mu | b_mu; W_sd | b_sd]
// (the critic is dropped; means first, as head.hpp; the b_ blocks exist with
// baseline.readout_bias, all or none). A baseline's W_a is its stacked W, computed but unused.
#pragma once

#include <Eigen/Core>
#include <optional>

#include "spsarl/optim/blocks.hpp"
#include "spsarl/policy/linear_readout.hpp"

namespace spsarl::baselines {

struct ActingPolicy {
  Eigen::VectorXd esn_theta;                     ///< laid out by the ESN's layout
  std::optional<policy::LinearReadout> readout;  ///< a baseline's readout; none for SPSA
};

/// The policy of `theta` (laid out by `layout`, one of the layouts above) on the policy that `esn`
/// (policy::policy_layout of the run's policy) lays out; a θ laid out as `esn` itself (an SPSA
/// run of any policy type) acts as it is. Throws std::invalid_argument naming the
/// blocks when the layout is none of those or its shapes do not match `esn`.
[[nodiscard]] ActingPolicy acting_policy(const optim::BlockLayout& layout,
                                         const Eigen::VectorXd& theta,
                                         const optim::BlockLayout& esn);

}  // namespace spsarl::baselines
