// The policy types and their factory, keyed by `policy.type`: each type's θ layout, its keyed
// initial θ, its Core, and what it costs (memory, multiply-adds per step). The trainer, the
// evaluators and the memory estimate build policies only through these functions.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include "spsarl/core/enum_names.hpp"
#include "spsarl/optim/blocks.hpp"
#include "spsarl/policy/core.hpp"
#include "spsarl/policy/esn.hpp"

namespace spsarl::policy {

enum class PolicyType { kEsn, kGru, kLstm, kMlp, kLinear };

/// The names `policy.type` takes, one per type.
inline constexpr core::EnumNames<PolicyType, 5> kPolicyTypeNames{{
    {"esn", PolicyType::kEsn},
    {"gru", PolicyType::kGru},
    {"lstm", PolicyType::kLstm},
    {"mlp", PolicyType::kMlp},
    {"linear", PolicyType::kLinear},
}};
[[nodiscard]] constexpr const auto& enum_names(PolicyType) noexcept { return kPolicyTypeNames; }
[[nodiscard]] std::string_view to_string(PolicyType t) noexcept;
/// One of kPolicyTypeNames (exact spelling); std::invalid_argument otherwise.
[[nodiscard]] PolicyType parse_policy_type(std::string_view name);
/// Whether the type keeps a state between steps (all but mlp and linear).
[[nodiscard]] constexpr bool is_recurrent(PolicyType t) noexcept {
  return t == PolicyType::kEsn || t == PolicyType::kGru || t == PolicyType::kLstm;
}

/// One reservoir of a deep ESN beyond the first (the first is PolicyConfig::esn).
struct EsnLayer {
  double leaking_rate = 0.3;
  double spectral_radius = 1.0;
};

/// Everything that shapes a policy's core. n_inputs and n_outputs are the filtered observation's
/// and the head's sizes; the other fields apply to the types named beside them.
struct PolicyConfig {
  PolicyType type = PolicyType::kEsn;
  int n_inputs = 0;
  int n_outputs = 0;
  /// esn: the (first) reservoir, with n_inputs/n_outputs equal to the fields above.
  EsnConfig esn;
  /// esn: the reservoirs stacked on the first (a deep ESN when non-empty); each is
  /// esn.reservoir_size units with esn's connectivities, its own leak and spectral radius.
  std::vector<EsnLayer> deep;
  int hidden_size = 32;         ///< gru, lstm, mlp: units per layer
  int layers = 1;               ///< gru, lstm, mlp: stacked layers
  double output_scaling = 0.1;  ///< gru, lstm, mlp: factor on the initial readout W_a
};

/// Throws std::invalid_argument if `config` cannot describe a policy of its type.
void check_policy_config(const PolicyConfig& config);

/// The blocks of θ, in order (docs: "Policy types"):
///  - esn: W_s, W_h, then W_s_l, W_h_l for each stacked reservoir l = 1.., then W_a;
///  - gru, lstm: per layer l (suffix _l from the second) W_x (gates × (inputs + 1), the last
///    column the gate biases) and W_h (gates × hidden); then W_a;
///  - mlp: per layer W_x (hidden × (inputs + 1)); then W_a;
///  - linear: W_a only.
/// W_a is the readout every type ends with; for every type but esn it has a bias column.
[[nodiscard]] optim::BlockLayout policy_layout(const PolicyConfig& config);

/// θ_0, a pure function of (config, run_seed): block b's draws come from
/// rng::Stream(Key{run_seed, Purpose::kInit, direction = b}). esn: initial_theta(esn, seed) for
/// one reservoir (the paper's), the same rule per reservoir for a deep ESN; gru, lstm, mlp:
/// every weight and bias U(-1/sqrt(fan), 1/sqrt(fan)) with fan the hidden size (gru, lstm) or
/// the layer's inputs (mlp), as PyTorch initialises them; W_a U[-0.5, 0.5) × output_scaling,
/// bias 0; linear: zero, as ARS starts.
[[nodiscard]] Eigen::VectorXd policy_initial_theta(const PolicyConfig& config, std::uint64_t run_seed);

/// The leading entries of θ_0 that the config alone fixes whatever method trains it: a single
/// ESN's reservoir (W_s, W_h: the baselines keep it, and `spsarl evaluate` checks a log against
/// it), and all of θ_0 for every other policy (only SPSA trains them).
[[nodiscard]] Eigen::Index fixed_part_size(const PolicyConfig& config);

/// A core of the config's type (std::invalid_argument on a bad config). θ is zero until set_theta.
[[nodiscard]] std::unique_ptr<Core> make_core(const PolicyConfig& config);

/// Bytes one core of `config` holds, for the up-front memory estimate.
[[nodiscard]] std::size_t policy_memory_bytes(const PolicyConfig& config);

/// Multiply-adds of one step (products only; the gates' nonlinearities are O(hidden)).
[[nodiscard]] std::int64_t policy_step_macs(const PolicyConfig& config);

}  // namespace spsarl::policy
