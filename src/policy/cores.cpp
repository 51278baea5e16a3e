// The gru, lstm, mlp, linear and deep-ESN cores (cores.hpp): set_theta copies θ's blocks into
// float storage in policy_layout's order; step runs each layer's products and gates.
#include "cores.hpp"

#include "gate_kernels.hpp"
#include "ordered_gemv.hpp"

#include <stdexcept>
#include <string>

namespace spsarl::policy::detail {
namespace {

using ConstMap = Eigen::Map<const Eigen::MatrixXd>;

void check_size(std::size_t got, std::size_t want, const char* what) {
  if (got != want)
    throw std::invalid_argument(std::string(what) + ": got " + std::to_string(got) + " entries, expected " +
                                std::to_string(want));
}

// y = W x or y += W x on ordered_gemv (W column-major, its leading dimension its row count).
void product(const Eigen::MatrixXf& w, const Eigen::VectorXf& x, Eigen::VectorXf& y, Gemv mode) noexcept {
  ordered_gemv(static_cast<std::size_t>(w.rows()), static_cast<std::size_t>(w.cols()), w.data(), x.data(), y.data(),
               mode);
}

// Consumes a block of `rows × cols` from θ at `offset` into a float matrix.
Eigen::Index take(std::span<const double> theta, Eigen::Index offset, Eigen::MatrixXf& m) {
  m = ConstMap(theta.data() + offset, m.rows(), m.cols()).cast<float>();
  return offset + m.size();
}

// A block with a bias column: the first `cols - 1` columns into `w`, the last into `b`.
Eigen::Index take_with_bias(std::span<const double> theta, Eigen::Index offset, Eigen::MatrixXf& w,
                            Eigen::VectorXf& b) {
  const ConstMap block(theta.data() + offset, w.rows(), w.cols() + 1);
  w = block.leftCols(w.cols()).cast<float>();
  b = block.col(w.cols()).cast<float>();
  return offset + block.size();
}

}  // namespace

FloatReadout::FloatReadout(int n_outputs, int n_features, ReadoutOrder order)
    : order_(order),
      w_(order == ReadoutOrder::kEigen ? Eigen::MatrixXf::Zero(n_outputs, n_features)
                                       : Eigen::MatrixXf::Zero(n_features, n_outputs)),
      b_(Eigen::VectorXf::Zero(n_outputs)),
      y_f_(Eigen::VectorXf::Zero(n_outputs)),
      y_(Eigen::VectorXd::Zero(n_outputs)) {}

void FloatReadout::set(const double* w_a) noexcept {
  const Eigen::Index outputs = b_.size(), features = order_ == ReadoutOrder::kEigen ? w_.cols() : w_.rows();
  const ConstMap block(w_a, outputs, features + 1);
  if (order_ == ReadoutOrder::kEigen) {
    w_ = block.leftCols(features).cast<float>();
  } else {
    w_ = block.leftCols(features).transpose().cast<float>();  // column o of w_ is output o's row
  }
  b_ = block.col(features).cast<float>();
}

std::span<const double> FloatReadout::apply(const Eigen::VectorXf& f) noexcept {
  if (order_ == ReadoutOrder::kLanes) {
    lane_dot_rows(static_cast<std::size_t>(w_.cols()), static_cast<std::size_t>(w_.rows()), w_.data(), f.data(),
                  y_f_.data());
  } else if (w_.rows() == 1) {
    // Eigen computes a one-row product as a dot product, in another order than its column-major
    // kernel's, which ordered_gemv keeps: a single output stays on Eigen.
    y_f_.noalias() = w_ * f;
  } else {
    product(w_, f, y_f_, Gemv::kAssign);
  }
  y_f_ += b_;
  y_ = y_f_.cast<double>();
  return output();
}

GatedCore::GatedCore(const PolicyConfig& c, int gates)
    : gates_(gates),
      n_in_(c.n_inputs),
      n_out_(c.n_outputs),
      n_(c.hidden_size),
      theta_size_(optim::layout_size(policy_layout(c))),  // validates c
      s_(Eigen::VectorXf::Zero(c.n_inputs)),
      readout_(c.n_outputs, c.hidden_size, ReadoutOrder::kEigen),
      features_(Eigen::VectorXd::Zero(c.hidden_size)) {
  const Eigen::Index rows = static_cast<Eigen::Index>(gates) * n_;
  for (int l = 0; l < c.layers; ++l) {
    Layer layer;
    layer.w_x = Eigen::MatrixXf::Zero(rows, l == 0 ? n_in_ : n_);
    layer.b = Eigen::VectorXf::Zero(rows);
    layer.w_h = Eigen::MatrixXf::Zero(rows, n_);
    layer.g = Eigen::VectorXf::Zero(rows);
    layer.gh = Eigen::VectorXf::Zero(rows);
    layer.h = Eigen::VectorXf::Zero(n_);
    layer.c = Eigen::VectorXf::Zero(gates == 4 ? n_ : 0);
    layer.act = Eigen::VectorXf::Zero(static_cast<Eigen::Index>(gates == 3 ? 2 : 4) * n_);
    layers_.push_back(std::move(layer));
  }
}

void GatedCore::set_theta(std::span<const double> theta) {
  check_size(theta.size(), static_cast<std::size_t>(theta_size_), "set_theta (gated core)");
  Eigen::Index at = 0;
  for (Layer& l : layers_) {
    at = take_with_bias(theta, at, l.w_x, l.b);
    at = take(theta, at, l.w_h);
  }
  readout_.set(theta.data() + at);
}

void GatedCore::reset() noexcept {
  for (Layer& l : layers_) {
    l.h.setZero();
    l.c.setZero();
  }
}

// PyTorch's GRU, with one bias per gate (on the input side):
//   z = σ(W_xz x + W_hz h + b_z), r = σ(W_xr x + W_hr h + b_r),
//   n = tanh(W_xn x + b_n + r ⊙ (W_hn h)), h' = (1 − z) ⊙ n + z ⊙ h.
void GatedCore::step_gru(Layer& l, const Eigen::VectorXf& x) noexcept {
  product(l.w_x, x, l.g, Gemv::kAssign);
  product(l.w_h, l.h, l.gh, Gemv::kAssign);
  gru_gates(static_cast<std::size_t>(n_), l.g.data(), l.b.data(), l.gh.data(), l.act.data(), l.h.data());
}

// The LSTM of Hochreiter and Schmidhuber with a forget gate (PyTorch's gate order i, f, g, o):
//   [i f g o] = W_x x + b + W_h h, c' = σ(f) ⊙ c + σ(i) ⊙ tanh(g), h' = σ(o) ⊙ tanh(c').
void GatedCore::step_lstm(Layer& l, const Eigen::VectorXf& x) noexcept {
  product(l.w_x, x, l.g, Gemv::kAssign);
  l.g += l.b;
  product(l.w_h, l.h, l.g, Gemv::kAccumulate);
  lstm_gates(static_cast<std::size_t>(n_), l.g.data(), l.act.data(), l.c.data(), l.h.data());
}

std::span<const double> GatedCore::step(std::span<const double> input) {
  check_size(input.size(), static_cast<std::size_t>(n_in_), "step (gated core) input");
  s_ = Eigen::Map<const Eigen::VectorXd>(input.data(), n_in_).cast<float>();
  const Eigen::VectorXf* x = &s_;
  for (Layer& l : layers_) {
    if (gates_ == 3) {
      step_gru(l, *x);
    } else {
      step_lstm(l, *x);
    }
    x = &l.h;
  }
  return readout_.apply(*x);
}

std::span<const double> GatedCore::features() const noexcept {
  features_ = layers_.back().h.cast<double>();
  return {features_.data(), static_cast<std::size_t>(features_.size())};
}

MlpCore::MlpCore(const PolicyConfig& c)
    : n_in_(c.n_inputs),
      n_out_(c.n_outputs),
      theta_size_(optim::layout_size(policy_layout(c))),
      s_(Eigen::VectorXf::Zero(c.n_inputs)),
      readout_(c.n_outputs, c.hidden_size, ReadoutOrder::kLanes),
      features_(Eigen::VectorXd::Zero(c.hidden_size)) {
  for (int l = 0; l < c.layers; ++l)
    layers_.push_back(Layer{.w = Eigen::MatrixXf::Zero(c.hidden_size, l == 0 ? n_in_ : c.hidden_size),
                            .b = Eigen::VectorXf::Zero(c.hidden_size),
                            .h = Eigen::VectorXf::Zero(c.hidden_size)});
}

void MlpCore::set_theta(std::span<const double> theta) {
  check_size(theta.size(), static_cast<std::size_t>(theta_size_), "set_theta (mlp)");
  Eigen::Index at = 0;
  for (Layer& l : layers_) at = take_with_bias(theta, at, l.w, l.b);
  readout_.set(theta.data() + at);
}

std::span<const double> MlpCore::step(std::span<const double> input) {
  check_size(input.size(), static_cast<std::size_t>(n_in_), "step (mlp) input");
  s_ = Eigen::Map<const Eigen::VectorXd>(input.data(), n_in_).cast<float>();
  const Eigen::VectorXf* x = &s_;
  for (Layer& l : layers_) {
    product(l.w, *x, l.h, Gemv::kAssign);
    bias_tanh(static_cast<std::size_t>(l.h.size()), l.b.data(), l.h.data());
    x = &l.h;
  }
  return readout_.apply(*x);
}

std::span<const double> MlpCore::features() const noexcept {
  features_ = layers_.back().h.cast<double>();
  return {features_.data(), static_cast<std::size_t>(features_.size())};
}

LinearCore::LinearCore(const PolicyConfig& c)
    : w_(Eigen::MatrixXd::Zero(c.n_outputs, c.n_inputs)),
      b_(Eigen::VectorXd::Zero(c.n_outputs)),
      s_(Eigen::VectorXd::Zero(c.n_inputs)),
      y_(Eigen::VectorXd::Zero(c.n_outputs)) {
  check_policy_config(c);
}

void LinearCore::set_theta(std::span<const double> theta) {
  check_size(theta.size(), static_cast<std::size_t>(theta_size()), "set_theta (linear)");
  const ConstMap block(theta.data(), w_.rows(), w_.cols() + 1);
  w_ = block.leftCols(w_.cols());
  b_ = block.col(w_.cols());
}

std::span<const double> LinearCore::step(std::span<const double> input) {
  check_size(input.size(), static_cast<std::size_t>(s_.size()), "step (linear) input");
  s_ = Eigen::Map<const Eigen::VectorXd>(input.data(), s_.size());
  y_.noalias() = w_ * s_;
  y_ += b_;
  return {y_.data(), static_cast<std::size_t>(y_.size())};
}

DeepEsnCore::DeepEsnCore(const PolicyConfig& c)
    : n_in_(c.n_inputs),
      n_out_(c.n_outputs),
      n_(c.esn.reservoir_size),
      theta_size_(optim::layout_size(policy_layout(c))) {
  const auto count = static_cast<Eigen::Index>(c.deep.size() + 1);
  for (Eigen::Index l = 0; l < count; ++l) {
    const double leak = l == 0 ? c.esn.leaking_rate : c.deep[static_cast<std::size_t>(l - 1)].leaking_rate;
    layers_.push_back(Layer{.w_s = Eigen::MatrixXf::Zero(n_, l == 0 ? n_in_ : n_),
                            .w_h = Eigen::MatrixXf::Zero(n_, n_),
                            .pre = Eigen::VectorXf::Zero(n_),
                            .leak = static_cast<float>(leak),
                            .keep = static_cast<float>(1.0 - leak)});
  }
  s_ = Eigen::VectorXf::Zero(n_in_);
  states_ = Eigen::VectorXf::Zero(count * n_);
  w_a_ = Eigen::MatrixXf::Zero(n_out_, count * n_);
  y_f_ = Eigen::VectorXf::Zero(n_out_);
  y_ = Eigen::VectorXd::Zero(n_out_);
  features_ = Eigen::VectorXd::Zero(count * n_);
}

void DeepEsnCore::set_theta(std::span<const double> theta) {
  check_size(theta.size(), static_cast<std::size_t>(theta_size_), "set_theta (deep esn)");
  Eigen::Index at = 0;
  for (Layer& l : layers_) {
    at = take(theta, at, l.w_s);
    at = take(theta, at, l.w_h);
  }
  take(theta, at, w_a_);
}

void DeepEsnCore::reset() noexcept { states_.setZero(); }

// Eq. (3) per reservoir, h_l = (1 − β_l) h_l + β_l tanh(W_h_l h_l + W_s_l x_l) with x_0 = s_t and
// x_l = h_{l−1} (already updated this step); eq. (4) on all states: y = W_a [h_0; h_1; ...].
std::span<const double> DeepEsnCore::step(std::span<const double> input) {
  check_size(input.size(), static_cast<std::size_t>(n_in_), "step (deep esn) input");
  s_ = Eigen::Map<const Eigen::VectorXd>(input.data(), n_in_).cast<float>();
  for (std::size_t l = 0; l < layers_.size(); ++l) {
    Layer& layer = layers_[l];
    auto h = states_.segment(static_cast<Eigen::Index>(l) * n_, n_);
    layer.pre.noalias() = layer.w_h * h;
    if (l == 0) {
      layer.pre.noalias() += layer.w_s * s_;
    } else {
      layer.pre.noalias() += layer.w_s * states_.segment(static_cast<Eigen::Index>(l - 1) * n_, n_);
    }
    h.array() = layer.keep * h.array() + layer.leak * layer.pre.array().tanh();
  }
  y_f_.noalias() = w_a_ * states_;
  y_ = y_f_.cast<double>();
  return {y_.data(), static_cast<std::size_t>(y_.size())};
}

std::span<const double> DeepEsnCore::features() const noexcept {
  features_ = states_.cast<double>();
  return {features_.data(), static_cast<std::size_t>(features_.size())};
}

}  // namespace spsarl::policy::detail
