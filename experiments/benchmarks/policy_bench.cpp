// Benchmarks of the policy layer: one ESN step (40 units) for the implementation alternatives
// that were considered, and whole rollouts (env + filter + ESN + head) in steps per second.
//
// Run with --benchmark_repetitions=5 --benchmark_report_aggregates_only=true for medians.
#include "spsarl/env/observation_filter.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/policy/esn.hpp"
#include "spsarl/policy/esn_reference.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/rng/keyed.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using namespace spsarl;
using policy::EsnConfig;

EsnConfig bench_config() { return EsnConfig{.n_inputs = 4, .n_outputs = 3}; }

std::span<const double> as_span(const Eigen::VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

// 1024 standardised-looking inputs, cycled through.
std::vector<double> bench_inputs(int n_in) {
  rng::Stream s(rng::Key{.run_seed = 1, .purpose = rng::Purpose::kTest});
  std::vector<double> v(static_cast<std::size_t>(1024 * n_in));
  for (double& x : v) x = s.uniform(-1.7, 1.7);
  return v;
}

// Alternative B: double storage and Eigen products, tanh by the same odd/even rational as
// Eigen's float tanh but evaluated in double in a plain loop that GCC vectorises (2 lanes).
class DoubleRationalEsn {
 public:
  explicit DoubleRationalEsn(const EsnConfig& c) : ref_layout_(policy::esn_layout(c)), beta_(c.leaking_rate) {
    w_s_.resize(c.reservoir_size, c.n_inputs);
    w_h_.resize(c.reservoir_size, c.reservoir_size);
    w_a_.resize(c.n_outputs, c.reservoir_size);
    h_ = Eigen::VectorXd::Zero(c.reservoir_size);
    pre_ = h_;
    y_ = Eigen::VectorXd::Zero(c.n_outputs);
  }
  void set_theta(std::span<const double> t) {
    w_s_ = Eigen::Map<const Eigen::MatrixXd>(t.data() + ref_layout_[0].offset, w_s_.rows(), w_s_.cols());
    w_h_ = Eigen::Map<const Eigen::MatrixXd>(t.data() + ref_layout_[1].offset, w_h_.rows(), w_h_.cols());
    w_a_ = Eigen::Map<const Eigen::MatrixXd>(t.data() + ref_layout_[2].offset, w_a_.rows(), w_a_.cols());
  }
  std::span<const double> step(std::span<const double> in) {
    const Eigen::Map<const Eigen::VectorXd> s(in.data(), static_cast<Eigen::Index>(in.size()));
    pre_.noalias() = w_h_ * h_;
    pre_.noalias() += w_s_ * s;
    double* __restrict h = h_.data();
    const double* __restrict p = pre_.data();
    for (Eigen::Index i = 0; i < h_.size(); ++i) {
      const double x = std::min(std::max(p[i], -7.90531110763549805), 7.90531110763549805);
      const double x2 = x * x;
      double num = x2 * -2.76076847742355e-16 + 2.00018790482477e-13;
      num = x2 * num + -8.60467152213735e-11;
      num = x2 * num + 5.12229709037114e-08;
      num = x2 * num + 1.48572235717979e-05;
      num = x2 * num + 6.37261928875436e-04;
      num = x2 * num + 4.89352455891786e-03;
      num = x * num;
      double den = x2 * 1.19825839466702e-06 + 1.18534705686654e-04;
      den = x2 * den + 2.26843463243900e-03;
      den = x2 * den + 4.89352518554385e-03;
      h[i] = (1.0 - beta_) * h[i] + beta_ * (num / den);
    }
    y_.noalias() = w_a_ * h_;
    return {y_.data(), static_cast<std::size_t>(y_.size())};
  }

 private:
  optim::BlockLayout ref_layout_;
  double beta_;
  Eigen::MatrixXd w_s_, w_h_, w_a_;
  Eigen::VectorXd h_, pre_, y_;
};

// Alternative C: float storage with Eigen's general mat-vec products and Eigen's float tanh.
class FloatGemvEsn {
 public:
  explicit FloatGemvEsn(const EsnConfig& c) : layout_(policy::esn_layout(c)), beta_(static_cast<float>(c.leaking_rate)) {
    w_s_.resize(c.reservoir_size, c.n_inputs);
    w_h_.resize(c.reservoir_size, c.reservoir_size);
    w_a_.resize(c.n_outputs, c.reservoir_size);
    h_ = Eigen::VectorXf::Zero(c.reservoir_size);
    pre_ = h_;
    s_ = Eigen::VectorXf::Zero(c.n_inputs);
    y_ = Eigen::VectorXf::Zero(c.n_outputs);
    y_out_ = Eigen::VectorXd::Zero(c.n_outputs);
  }
  void set_theta(std::span<const double> t) {
    w_s_ = Eigen::Map<const Eigen::MatrixXd>(t.data() + layout_[0].offset, w_s_.rows(), w_s_.cols()).cast<float>();
    w_h_ = Eigen::Map<const Eigen::MatrixXd>(t.data() + layout_[1].offset, w_h_.rows(), w_h_.cols()).cast<float>();
    w_a_ = Eigen::Map<const Eigen::MatrixXd>(t.data() + layout_[2].offset, w_a_.rows(), w_a_.cols()).cast<float>();
  }
  std::span<const double> step(std::span<const double> in) {
    s_ = Eigen::Map<const Eigen::VectorXd>(in.data(), static_cast<Eigen::Index>(in.size())).cast<float>();
    pre_.noalias() = w_h_ * h_;
    pre_.noalias() += w_s_ * s_;
    h_.array() = (1.0f - beta_) * h_.array() + beta_ * pre_.array().tanh();
    y_.noalias() = w_a_ * h_;
    y_out_ = y_.cast<double>();
    return {y_out_.data(), static_cast<std::size_t>(y_out_.size())};
  }

 private:
  optim::BlockLayout layout_;
  float beta_;
  Eigen::MatrixXf w_s_, w_h_, w_a_;
  Eigen::VectorXf h_, pre_, s_, y_;
  Eigen::VectorXd y_out_;
};

template <class EsnT>
void BM_EsnStep(benchmark::State& state) {
  const EsnConfig c = bench_config();
  const Eigen::VectorXd theta = policy::initial_theta(c, 1);
  EsnT esn(c);
  esn.set_theta(as_span(theta));
  const std::vector<double> inputs = bench_inputs(c.n_inputs);
  std::size_t t = 0;
  for (auto _ : state) {
    const std::span<const double> y = esn.step(std::span<const double>(inputs.data() + 4 * t, 4));
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
    t = (t + 1) & 1023;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_TEMPLATE(BM_EsnStep, policy::ReferenceEsn)->Name("EsnStep/A_naive_double");
BENCHMARK_TEMPLATE(BM_EsnStep, DoubleRationalEsn)->Name("EsnStep/B_double_rational_tanh");
BENCHMARK_TEMPLATE(BM_EsnStep, FloatGemvEsn)->Name("EsnStep/C_float_eigen_gemv");
BENCHMARK_TEMPLATE(BM_EsnStep, policy::Esn)->Name("EsnStep/D_chosen_float_blocked");

// A whole rollout: items per second = environment steps per second (one core).
void BM_Rollout(benchmark::State& state, const char* id, policy::HeadKind head, EsnConfig base) {
  const std::unique_ptr<env::Env> e = env::make(id);
  const env::ObservationFilter filter(*e, env::ObservationMode::kPositions);
  policy::Policy pol(policy::esn_config_for(*e, filter, head, base), head);
  const Eigen::VectorXd theta = policy::policy_initial_theta(pol.config(), 7);
  std::int64_t steps = 0;
  std::uint64_t episode = 0;
  double total = 0.0;
  for (auto _ : state) {
    rng::Stream actions(rng::Key{.run_seed = 7, .purpose = rng::Purpose::kAction, .episode = episode});
    const policy::EpisodeResult r = policy::run_episode(*e, filter, pol, as_span(theta), episode, actions);
    steps += r.steps;
    total += r.total_reward;
    ++episode;
  }
  benchmark::DoNotOptimize(total);
  state.SetItemsProcessed(steps);
  state.counters["steps/episode"] = static_cast<double>(steps) / static_cast<double>(episode);
}

// Table 1 configurations of the four experiments.
BENCHMARK_CAPTURE(BM_Rollout, Acrobot_greedy, "Acrobot-v1", policy::HeadKind::kGreedy,
                  EsnConfig{.input_connectivity = 0.7, .reservoir_connectivity = 0.7, .output_scaling = 0.1});
BENCHMARK_CAPTURE(BM_Rollout, Acrobot_softmax, "Acrobot-v1", policy::HeadKind::kSoftmax,
                  EsnConfig{.input_connectivity = 0.3, .reservoir_connectivity = 0.7, .output_scaling = 1e-5});
BENCHMARK_CAPTURE(BM_Rollout, MountainCar_greedy, "MountainCar-v0", policy::HeadKind::kGreedy,
                  EsnConfig{.input_connectivity = 0.3, .reservoir_connectivity = 0.3, .output_scaling = 0.1});
BENCHMARK_CAPTURE(BM_Rollout, MountainCarContinuous_gaussian, "MountainCarContinuous-v0",
                  policy::HeadKind::kGaussian,
                  EsnConfig{.input_connectivity = 0.7, .reservoir_connectivity = 0.7, .output_scaling = 1e-2});


// Dense against sparse (CSC) W_h kernel over reservoir size n and density (non-zeros per row
// / n): the measurement behind policy::sparse_kernel_pays. θ is filled directly (uniform
// entries, W_h scaled to keep the state in tanh's range) so no eigensolver runs in set-up.
// Args: n, density in per mille, kernel (0 dense, 1 sparse).
void BM_EsnStepKernel(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const double density = static_cast<double>(state.range(1)) / 1000.0;
  EsnConfig c{.n_inputs = 2, .n_outputs = 3, .reservoir_size = n, .input_connectivity = 1.0,
              .reservoir_connectivity = density,
              .kernel = state.range(2) == 0 ? policy::EsnKernel::kDense : policy::EsnKernel::kSparse};
  const optim::BlockLayout l = policy::esn_layout(c);
  const int per_row = policy::nonzeros_per_row(density, n);
  Eigen::VectorXd theta = Eigen::VectorXd::Zero(optim::layout_size(l));
  rng::Stream s(rng::Key{.run_seed = 3});
  for (Eigen::Index i = 0; i < l[0].size(); ++i) theta[i] = s.uniform(-0.5, 0.5);
  const double scale = 2.0 / std::sqrt(static_cast<double>(per_row));
  for (int j = 0; j < n; ++j)  // per_row entries per column: the same count per row on average
    for (int q = 0; q < per_row; ++q)
      theta[l[1].offset + static_cast<Eigen::Index>(j) * n + static_cast<Eigen::Index>(s.below(static_cast<std::uint64_t>(n)))] =
          s.uniform(-0.5, 0.5) * scale;
  for (Eigen::Index i = 0; i < l[2].size(); ++i) theta[l[2].offset + i] = s.uniform(-0.5, 0.5);
  policy::Esn esn(c);
  esn.set_theta(as_span(theta));
  if ((state.range(2) == 1) != esn.using_sparse()) state.SkipWithError("kernel not as requested");
  const std::vector<double> inputs = bench_inputs(c.n_inputs);
  std::size_t t = 0;
  for (auto _ : state) {
    const std::span<const double> y = esn.step(std::span<const double>(inputs.data() + 2 * t, 2));
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
    t = (t + 1) & 1023;
  }
  state.counters["nnz_per_row"] = per_row;
}
BENCHMARK(BM_EsnStepKernel)
    ->ArgsProduct({{100, 200, 1000, 5000}, {10, 50, 100, 200, 300, 500}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
