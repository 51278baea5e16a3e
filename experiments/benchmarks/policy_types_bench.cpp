// One policy step per type (esn, gru, lstm, mlp) at hidden sizes 32, 128 and 512, against the
// floor of the same step: Eigen's float matrix-vector products of the same shapes, with nothing
// else (no gates, no nonlinearity, no conversions). experiments/benchmarks/policy_speed.sh turns
// the pairs into the ratio table of docs/performance.md.
#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <memory>
#include <vector>

#include "spsarl/policy/policy_type.hpp"

namespace {

using spsarl::policy::PolicyConfig;
using spsarl::policy::PolicyType;

constexpr int kInputs = 4;   // a partially observed control task's view
constexpr int kOutputs = 2;  // a Gaussian head on one action

PolicyConfig config_for(PolicyType type, int hidden) {
  PolicyConfig c;
  c.type = type, c.n_inputs = kInputs, c.n_outputs = kOutputs, c.hidden_size = hidden;
  c.esn = spsarl::policy::EsnConfig{.n_inputs = kInputs, .n_outputs = kOutputs, .reservoir_size = hidden,
                                    .input_connectivity = 1.0, .reservoir_connectivity = 1.0,
                                    .kernel = spsarl::policy::EsnKernel::kDense};
  return c;
}

std::vector<double> inputs() {
  std::vector<double> x(1024 * kInputs);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = 0.5 * std::sin(0.37 * static_cast<double>(i));
  return x;
}

void BM_CoreStep(benchmark::State& state, PolicyType type) {
  const PolicyConfig c = config_for(type, static_cast<int>(state.range(0)));
  const auto core = spsarl::policy::make_core(c);
  Eigen::VectorXd theta = spsarl::policy::policy_initial_theta(c, 1);
  core->set_theta({theta.data(), static_cast<std::size_t>(theta.size())});
  core->reset();
  const std::vector<double> x = inputs();
  std::size_t t = 0;
  for (auto _ : state) {
    const std::span<const double> y = core->step(std::span<const double>(x.data() + kInputs * t, kInputs));
    benchmark::DoNotOptimize(y.data());
    benchmark::ClobberMemory();
    t = (t + 1) & 1023;
  }
  state.counters["macs"] = static_cast<double>(spsarl::policy::policy_step_macs(c));
}

// The products alone: each block of θ (its float matrix) times a vector of its column count.
void BM_EigenProducts(benchmark::State& state, PolicyType type) {
  const PolicyConfig c = config_for(type, static_cast<int>(state.range(0)));
  std::vector<Eigen::MatrixXf> w;
  std::vector<Eigen::VectorXf> x, y;
  for (const auto& b : spsarl::policy::policy_layout(c)) {
    w.push_back(Eigen::MatrixXf::Random(b.rows, b.cols) * 0.1f);
    x.push_back(Eigen::VectorXf::Random(b.cols));
    y.push_back(Eigen::VectorXf::Zero(b.rows));
  }
  for (auto _ : state) {
    for (std::size_t i = 0; i < w.size(); ++i) y[i].noalias() = w[i] * x[i];
    benchmark::DoNotOptimize(y.back().data());
    benchmark::ClobberMemory();
  }
}

#define SPSARL_TYPE_BENCH(name, type)                                                                  \
  BENCHMARK_CAPTURE(BM_CoreStep, name, type)->Arg(32)->Arg(128)->Arg(512)->Unit(benchmark::kNanosecond); \
  BENCHMARK_CAPTURE(BM_EigenProducts, name, type)->Arg(32)->Arg(128)->Arg(512)->Unit(benchmark::kNanosecond)
SPSARL_TYPE_BENCH(esn, PolicyType::kEsn);
SPSARL_TYPE_BENCH(gru, PolicyType::kGru);
SPSARL_TYPE_BENCH(lstm, PolicyType::kLstm);
SPSARL_TYPE_BENCH(mlp, PolicyType::kMlp);

}  // namespace
