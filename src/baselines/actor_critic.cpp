// One-step actor-critic on linear readouts: see actor_critic.hpp.
#include "spsarl/baselines/actor_critic.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "spsarl/policy/head.hpp"

namespace spsarl::baselines {
namespace {

double sigmoid(double x) noexcept { return 1.0 / (1.0 + std::exp(-x)); }  // d softplus / dx

constexpr double kHalfLog2PiE = 1.4189385332046727;  // ½ log 2πe
double normal_pdf(double z) noexcept { return 0.3989422804014327 * std::exp(-0.5 * z * z); }
double normal_cdf(double z) noexcept { return 0.5 * std::erfc(-z * 0.7071067811865476); }
double p_log_p(double p) noexcept { return p > 0.0 ? p * std::log(p) : 0.0; }

}  // namespace

ClippedEntropy clipped_gaussian_entropy(double mu, double sd, double low, double high) noexcept {
  const double a = (low - mu) / sd, b = (high - mu) / sd;
  const double pa = normal_pdf(a), pb = normal_pdf(b);
  const double p_lo = normal_cdf(a), p_hi = normal_cdf(-b), inside = normal_cdf(b) - p_lo;
  const double g = std::log(sd) + kHalfLog2PiE;  // −log of the density at z = 0, plus ½
  ClippedEntropy e;
  e.value = -p_log_p(p_lo) - p_log_p(p_hi) + inside * g - 0.5 * (b * pb - a * pa);
  // ∂H/∂α and ∂H/∂b at fixed σ (φ(z) log Φ(z) → 0 where Φ underflows), then α, b → μ, σ.
  const double log_lo = p_lo > 0.0 ? std::log(p_lo) : 0.0, log_hi = p_hi > 0.0 ? std::log(p_hi) : 0.0;
  const double dh_da = -pa * (log_lo + 1.0 + g) + 0.5 * pa * (1.0 - a * a);
  const double dh_db = pb * (log_hi + 1.0 + g) - 0.5 * pb * (1.0 - b * b);
  e.d_mu = -(dh_da + dh_db) / sd;
  e.d_sd = (inside - a * dh_da - b * dh_db) / sd;
  return e;
}

namespace {

std::span<const double> as_span(const Eigen::VectorXd& v) noexcept {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

}  // namespace

LinearActorCritic::LinearActorCritic(const ActorCriticOptions& o)
    : o_(o),
      w_pi_(Eigen::MatrixXd::Zero(o.kind == ActorKind::kSoftmax ? o.n_actions : 2 * o.n_actions, o.n_features)),
      w_v_(Eigen::VectorXd::Zero(o.n_features)),
      actor_opt_(o.actor, w_pi_.size()),
      critic_opt_(o.critic, o.n_features),
      h_(Eigen::VectorXd::Zero(o.n_features)),
      y_(Eigen::VectorXd::Zero(w_pi_.rows())),
      p_(Eigen::VectorXd::Zero(w_pi_.rows())),
      x_(Eigen::VectorXd::Zero(o.n_actions)),
      low_(Eigen::VectorXd::Zero(o.n_actions)),
      high_(Eigen::VectorXd::Zero(o.n_actions)),
      grad_y_(Eigen::VectorXd::Zero(w_pi_.rows())),
      grad_w_(Eigen::MatrixXd::Zero(w_pi_.rows(), o.n_features)),
      grad_v_(Eigen::VectorXd::Zero(o.n_features)) {
  if (o.n_actions < 1 || o.n_features < 1) throw std::invalid_argument("LinearActorCritic: sizes must be positive");
  if (!(o.discount >= 0.0 && o.discount <= 1.0)) throw std::invalid_argument("LinearActorCritic: discount outside [0, 1]");
}

int LinearActorCritic::act(const Eigen::Ref<const Eigen::VectorXd>& h, rng::Stream& stream) noexcept {
  h_ = h;
  y_.noalias() = w_pi_ * h_;
  a_ = policy::softmax_action(as_span(y_), stream);
  return a_;
}

void LinearActorCritic::act(const Eigen::Ref<const Eigen::VectorXd>& h, std::span<const double> low,
                            std::span<const double> high, rng::Stream& stream, std::span<double> action) noexcept {
  h_ = h;
  y_.noalias() = w_pi_ * h_;
  const Eigen::Index n = o_.n_actions;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double sd = policy::softplus(y_[n + i]) + kMinSd;
    x_[i] = y_[i] + sd * stream.normal();
    const auto k = static_cast<std::size_t>(i);
    low_[i] = low[k];
    high_[i] = high[k];
    action[k] = std::clamp(x_[i], low[k], high[k]);
  }
}

void LinearActorCritic::softmax_gradient(double delta) noexcept {
  policy::softmax_probabilities(as_span(y_), {p_.data(), static_cast<std::size_t>(p_.size())});
  // ∂ log π_a / ∂ y_j = 1[j = a] − π_j;  ∂H/∂y_j = −π_j (log π_j + H), H = −Σ π log π.
  double entropy = 0.0;
  for (Eigen::Index j = 0; j < p_.size(); ++j)
    if (p_[j] > 0.0) entropy -= p_[j] * std::log(p_[j]);
  for (Eigen::Index j = 0; j < p_.size(); ++j) {
    const double log_p = p_[j] > 0.0 ? std::log(p_[j]) : 0.0;
    grad_y_[j] = delta * ((j == a_ ? 1.0 : 0.0) - p_[j]) - o_.entropy_bonus * p_[j] * (log_p + entropy);
  }
}

void LinearActorCritic::gaussian_gradient(double delta) noexcept {
  // log N(x; μ, σ) = −log σ − (x − μ)² / 2σ² + const;  H = log σ + const.
  const Eigen::Index n = o_.n_actions;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double mu = y_[i], pre = y_[n + i];
    const double sd = policy::softplus(pre) + kMinSd;
    const double z = (x_[i] - mu) / sd;
    double dh_mu = 0.0, dh_sd = 1.0 / sd;  // unclipped: H = log σ + const
    if (o_.gaussian_entropy == GaussianEntropy::kClipped && o_.entropy_bonus != 0.0) {
      const ClippedEntropy e = clipped_gaussian_entropy(mu, sd, low_[i], high_[i]);
      dh_mu = e.d_mu;
      dh_sd = e.d_sd;
    }
    const double d_sd = delta * (z * z - 1.0) / sd + o_.entropy_bonus * dh_sd;
    grad_y_[i] = delta * z / sd + o_.entropy_bonus * dh_mu;
    grad_y_[n + i] = d_sd * sigmoid(pre);
  }
}

double LinearActorCritic::update(double reward, bool terminated,
                                 const Eigen::Ref<const Eigen::VectorXd>& h_next) noexcept {
  const double v = w_v_.dot(h_);
  const bool bootstrap = !terminated || o_.bootstrap_terminal;
  const double v_next = bootstrap ? w_v_.dot(h_next) : 0.0;
  const double delta = reward + o_.discount * v_next - v;

  if (o_.kind == ActorKind::kSoftmax) softmax_gradient(delta);
  else gaussian_gradient(delta);

  grad_v_ = -delta * h_;
  critic_opt_.step(w_v_, grad_v_);
  grad_w_.noalias() = -grad_y_ * h_.transpose();  // minimise the negated objective
  actor_opt_.step(Eigen::Map<Eigen::VectorXd>(w_pi_.data(), w_pi_.size()),
                  Eigen::Map<const Eigen::VectorXd>(grad_w_.data(), grad_w_.size()));
  return delta;
}

}  // namespace spsarl::baselines
