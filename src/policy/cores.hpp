// The cores of the policy types other than the single-reservoir ESN (policy/esn.hpp), private to
// the policy library: policy_type.cpp builds them, tests reach them through make_core.
//
// Storage and arithmetic: float weights and state, as the ESN keeps its reservoir in float. The
// gru, lstm and mlp cores run their products on ordered_gemv and their gates in fused loops
// (gate_kernels.hpp), both in the order and with the tanh of the Eigen expressions they replaced;
// the deep ESN uses Eigen's products and tanh, which on the portable build (SSE2, no FMA,
// -ffp-contract=off) have one summation order per shape. The linear policy alone computes in
// double, since its products are a few dozen multiply-adds and users replay externally trained W
// in float64. So every rank and every x86-64 machine computes the same bits.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "spsarl/policy/core.hpp"
#include "spsarl/policy/policy_type.hpp"

namespace spsarl::policy::detail {

/// The summation order of a FloatReadout: ordered_gemv's (Eigen's), or lane_dot_rows'.
enum class ReadoutOrder { kEigen, kLanes };

/// W_a [f; 1] in float from features f: the readout the gru, lstm and mlp cores end with.
///
/// The gru and lstm cores sum it in Eigen's order (kEigen), the mlp in eight lanes (kLanes). The
/// lanes are up to 6 times faster at 32 to 512 units (a 2-row readout in Eigen's order is two
/// chains of dependent adds), and for a 4-input MLP the readout is most of a step. The gated
/// cores keep Eigen's order so that the policy study's GRU and LSTM cells keep their bits; moving
/// them to kLanes changes their logs and means re-running those cells.
class FloatReadout {
 public:
  FloatReadout(int n_outputs, int n_features, ReadoutOrder order);
  /// Loads W_a (n_outputs × (n_features + 1), column-major, the last column the bias).
  void set(const double* w_a) noexcept;
  /// y = W f + b, returned in double.
  std::span<const double> apply(const Eigen::VectorXf& f) noexcept;
  [[nodiscard]] std::span<const double> output() const noexcept {
    return {y_.data(), static_cast<std::size_t>(y_.size())};
  }

 private:
  ReadoutOrder order_;
  Eigen::MatrixXf w_;  // column-major (kEigen) or row-major, one row per output (kLanes)
  Eigen::VectorXf b_, y_f_;
  Eigen::VectorXd y_;
};

/// Stacked gated recurrent layers: `Gates` = 3 (GRU) or 4 (LSTM) blocks of `hidden` rows.
class GatedCore final : public Core {
 public:
  GatedCore(const PolicyConfig& config, int gates);
  [[nodiscard]] int n_inputs() const noexcept override { return n_in_; }
  [[nodiscard]] int n_outputs() const noexcept override { return n_out_; }
  [[nodiscard]] Eigen::Index theta_size() const noexcept override { return theta_size_; }
  void set_theta(std::span<const double> theta) override;
  void reset() noexcept override;
  std::span<const double> step(std::span<const double> input) override;
  [[nodiscard]] std::span<const double> features() const noexcept override;

 private:
  struct Layer {
    Eigen::MatrixXf w_x;    // gates·n × inputs
    Eigen::VectorXf b;      // gates·n
    Eigen::MatrixXf w_h;    // gates·n × n
    Eigen::VectorXf g, gh;  // pre-activations of x and of h
    Eigen::VectorXf h, c;   // state (c: LSTM only)
    Eigen::VectorXf act;    // gate activations, scratch (GRU: z, r; LSTM: i, f, g, o)
  };
  void step_gru(Layer& l, const Eigen::VectorXf& x) noexcept;
  void step_lstm(Layer& l, const Eigen::VectorXf& x) noexcept;
  int gates_, n_in_, n_out_, n_;
  Eigen::Index theta_size_;
  std::vector<Layer> layers_;
  Eigen::VectorXf s_;
  FloatReadout readout_;
  // The last layer's h in double, converted when features() is asked for (the baselines and
  // recorders), not on every step of training.
  mutable Eigen::VectorXd features_;
};

/// tanh layers without state (mlp): h_l = tanh(W_x [h_{l-1}; 1]).
class MlpCore final : public Core {
 public:
  explicit MlpCore(const PolicyConfig& config);
  [[nodiscard]] int n_inputs() const noexcept override { return n_in_; }
  [[nodiscard]] int n_outputs() const noexcept override { return n_out_; }
  [[nodiscard]] Eigen::Index theta_size() const noexcept override { return theta_size_; }
  void set_theta(std::span<const double> theta) override;
  void reset() noexcept override {}
  std::span<const double> step(std::span<const double> input) override;
  [[nodiscard]] std::span<const double> features() const noexcept override;

 private:
  struct Layer {
    Eigen::MatrixXf w;
    Eigen::VectorXf b, h;
  };
  int n_in_, n_out_;
  Eigen::Index theta_size_;
  std::vector<Layer> layers_;
  Eigen::VectorXf s_;
  FloatReadout readout_;
  mutable Eigen::VectorXd features_;  // as GatedCore's
};

/// a = W s + b in double (the policy of ARS).
class LinearCore final : public Core {
 public:
  explicit LinearCore(const PolicyConfig& config);
  [[nodiscard]] int n_inputs() const noexcept override { return static_cast<int>(s_.size()); }
  [[nodiscard]] int n_outputs() const noexcept override { return static_cast<int>(y_.size()); }
  [[nodiscard]] Eigen::Index theta_size() const noexcept override { return w_.size() + b_.size(); }
  void set_theta(std::span<const double> theta) override;
  void reset() noexcept override {}
  std::span<const double> step(std::span<const double> input) override;
  [[nodiscard]] std::span<const double> features() const noexcept override {
    return {s_.data(), static_cast<std::size_t>(s_.size())};
  }

 private:
  Eigen::MatrixXd w_;
  Eigen::VectorXd b_, s_, y_;
};

/// Stacked leaky reservoirs (a deep ESN): reservoir l takes reservoir l-1's state (the first takes
/// s_t); W_a reads all states, concatenated. Dense float products.
class DeepEsnCore final : public Core {
 public:
  explicit DeepEsnCore(const PolicyConfig& config);
  [[nodiscard]] int n_inputs() const noexcept override { return n_in_; }
  [[nodiscard]] int n_outputs() const noexcept override { return n_out_; }
  [[nodiscard]] Eigen::Index theta_size() const noexcept override { return theta_size_; }
  void set_theta(std::span<const double> theta) override;
  void reset() noexcept override;
  std::span<const double> step(std::span<const double> input) override;
  [[nodiscard]] std::span<const double> features() const noexcept override;

 private:
  struct Layer {
    Eigen::MatrixXf w_s, w_h;
    Eigen::VectorXf pre;
    float leak = 0, keep = 0;
  };
  int n_in_, n_out_, n_;
  Eigen::Index theta_size_;
  std::vector<Layer> layers_;
  Eigen::VectorXf s_, states_;  // states_: every layer's h, concatenated (W_a's input)
  Eigen::MatrixXf w_a_;
  Eigen::VectorXf y_f_;
  Eigen::VectorXd y_;
  mutable Eigen::VectorXd features_;  // as GatedCore's
};

}  // namespace spsarl::policy::detail
