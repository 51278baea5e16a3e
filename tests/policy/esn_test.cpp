// Tests of the ESN: layout, keyed initialisation (sparsity, spectral radius, scaling,
// determinism), the echo state property, and the float kernel against the double reference.
#include "spsarl/policy/esn.hpp"

#include "spsarl/core/hash.hpp"
#include "spsarl/policy/esn_reference.hpp"
#include "spsarl/rng/keyed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <tuple>
#include <span>
#include <stdexcept>
#include <vector>

namespace spsarl::policy {
namespace {

EsnConfig acrobot_config() {
  return EsnConfig{.n_inputs = 4, .n_outputs = 3, .reservoir_size = 40, .input_connectivity = 0.7,
                   .reservoir_connectivity = 0.7, .spectral_radius = 1.0, .leaking_rate = 0.3,
                   .output_scaling = 0.1};
}

std::span<const double> as_span(const Eigen::VectorXd& v) {
  return {v.data(), static_cast<std::size_t>(v.size())};
}

struct Blocks {
  Eigen::MatrixXd w_s, w_h, w_a;
};
Blocks unpack(const EsnConfig& c, const Eigen::VectorXd& theta) {
  const optim::BlockLayout l = esn_layout(c);
  auto block = [&](int b) {
    return Eigen::MatrixXd(Eigen::Map<const Eigen::MatrixXd>(theta.data() + l[b].offset, l[b].rows, l[b].cols));
  };
  return {block(0), block(1), block(2)};
}

std::vector<double> random_input(rng::Stream& s, int n, double scale = 1.0) {
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = s.uniform(-scale, scale);
  return v;
}

TEST(EsnLayout, BlocksInOrderColumnMajor) {
  const EsnConfig c = acrobot_config();
  const optim::BlockLayout l = esn_layout(c);
  ASSERT_EQ(l.size(), 3u);
  EXPECT_EQ(l[0].name, "W_s");
  EXPECT_EQ(l[0].offset, 0);
  EXPECT_EQ(l[0].rows, 40);
  EXPECT_EQ(l[0].cols, 4);
  EXPECT_EQ(l[1].name, "W_h");
  EXPECT_EQ(l[1].offset, 160);
  EXPECT_EQ(l[1].rows, 40);
  EXPECT_EQ(l[1].cols, 40);
  EXPECT_EQ(l[2].name, "W_a");
  EXPECT_EQ(l[2].offset, 1760);
  EXPECT_EQ(l[2].rows, 3);
  EXPECT_EQ(l[2].cols, 40);
  EXPECT_EQ(optim::layout_size(l), 1880);
}

TEST(EsnConfig, RejectsNonsense) {
  EsnConfig c = acrobot_config();
  c.n_inputs = 0;
  EXPECT_THROW((void)esn_layout(c), std::invalid_argument);
  c = acrobot_config();
  c.reservoir_size = -1;
  EXPECT_THROW((void)initial_theta(c, 1), std::invalid_argument);
  c = acrobot_config();
  c.n_outputs = 0;
  EXPECT_THROW(Esn{c}, std::invalid_argument);
  c = acrobot_config();
  c.input_connectivity = 0.0;
  EXPECT_THROW((void)initial_theta(c, 1), std::invalid_argument);
  c = acrobot_config();
  c.leaking_rate = 1.5;
  EXPECT_THROW((void)initial_theta(c, 1), std::invalid_argument);
}

TEST(EsnInit, NonzerosPerRow) {
  EXPECT_EQ(nonzeros_per_row(0.7, 40), 28);
  EXPECT_EQ(nonzeros_per_row(0.3, 40), 12);
  EXPECT_EQ(nonzeros_per_row(0.7, 4), 3);
  EXPECT_EQ(nonzeros_per_row(0.3, 1), 1);
  EXPECT_EQ(nonzeros_per_row(1e-6, 40), 1);
  EXPECT_EQ(nonzeros_per_row(1.0, 40), 40);
  for (const auto& [ci, cr, n_in] : {std::tuple{0.7, 0.7, 4}, std::tuple{0.3, 0.3, 1}, std::tuple{0.3, 0.7, 4}}) {
    EsnConfig c = acrobot_config();
    c.n_inputs = n_in;
    c.input_connectivity = ci;
    c.reservoir_connectivity = cr;
    const Blocks b = unpack(c, initial_theta(c, 42));
    const int want_s = nonzeros_per_row(ci, n_in), want_h = nonzeros_per_row(cr, 40);
    for (Eigen::Index r = 0; r < 40; ++r) {
      EXPECT_EQ((b.w_s.row(r).array() != 0.0).count(), want_s) << "W_s row " << r;
      EXPECT_EQ((b.w_h.row(r).array() != 0.0).count(), want_h) << "W_h row " << r;
    }
    EXPECT_LE(b.w_s.cwiseAbs().maxCoeff(), 0.5);
  }
}

TEST(EsnInit, SpectralRadiusAsConfigured) {
  for (const double rho : {1.0, 0.9, 1.25}) {
    for (const double conn : {0.7, 0.3}) {
      EsnConfig c = acrobot_config();
      c.spectral_radius = rho;
      c.reservoir_connectivity = conn;
      const Blocks b = unpack(c, initial_theta(c, 7));
      EXPECT_NEAR(spectral_radius(b.w_h), rho, 1e-9) << "rho " << rho << " conn " << conn;
    }
  }
}

TEST(EsnInit, DegenerateReservoirThrows) {
  Eigen::MatrixXd zero = Eigen::MatrixXd::Zero(5, 5);
  EXPECT_THROW(scale_to_spectral_radius(zero, 1.0), std::runtime_error);
  Eigen::MatrixXd nilpotent = Eigen::MatrixXd::Zero(3, 3);
  nilpotent(0, 1) = 0.3;
  nilpotent(1, 2) = -0.2;
  EXPECT_THROW(scale_to_spectral_radius(nilpotent, 1.0), std::runtime_error);
}

TEST(EsnInit, OutputScaling) {
  for (const double scaling : {0.1, 1e-5, 1e-2}) {
    EsnConfig c = acrobot_config();
    c.output_scaling = scaling;
    const Blocks b = unpack(c, initial_theta(c, 3));
    EXPECT_LE(b.w_a.cwiseAbs().maxCoeff(), 0.5 * scaling);
    EXPECT_GT(b.w_a.cwiseAbs().maxCoeff(), 0.4 * scaling);  // 120 draws: the max is near 0.5
    EXPECT_EQ((b.w_a.array() != 0.0).count(), b.w_a.size());
  }
}

TEST(EsnInit, DeterministicPerSeed) {
  const EsnConfig c = acrobot_config();
  const Eigen::VectorXd a = initial_theta(c, 1234), b = initial_theta(c, 1234), d = initial_theta(c, 1235);
  EXPECT_EQ(a, b);  // bit for bit
  EXPECT_NE(a, d);
  // Each block differs between seeds, including the sparsity pattern.
  const Blocks ba = unpack(c, a), bd = unpack(c, d);
  EXPECT_NE(ba.w_s, bd.w_s);
  EXPECT_NE(ba.w_h, bd.w_h);
  EXPECT_NE(ba.w_a, bd.w_a);
  EXPECT_NE((ba.w_h.array() != 0.0).matrix(), (bd.w_h.array() != 0.0).matrix());
}

TEST(Esn, RejectsWrongSizes) {
  Esn esn(acrobot_config());
  EXPECT_EQ(esn.theta_size(), 1880);
  std::vector<double> theta(10);
  EXPECT_THROW(esn.set_theta(theta), std::invalid_argument);
  std::vector<double> input(3);
  EXPECT_THROW((void)esn.step(input), std::invalid_argument);
  std::vector<double> h(39);
  EXPECT_THROW(esn.set_state(h), std::invalid_argument);
}

// The float kernel against the double reference. The documented tolerance (esn.hpp) is 1e-5
// absolute on h and y over long runs: weights rounded to float (relative 6e-8) and Eigen's float
// tanh (absolute ~2e-7) do not accumulate because the reservoir is contracting.
void expect_matches_reference(const EsnConfig& c, std::uint64_t seed, int steps, double input_scale) {
  const Eigen::VectorXd theta = initial_theta(c, seed);
  Esn fast(c);
  ReferenceEsn ref(c);
  fast.set_theta(as_span(theta));
  ref.set_theta(as_span(theta));
  fast.reset();
  ref.reset();
  rng::Stream in(rng::Key{.run_seed = seed, .purpose = rng::Purpose::kTest});
  double max_h = 0.0, max_y = 0.0;
  for (int t = 0; t < steps; ++t) {
    const std::vector<double> s = random_input(in, c.n_inputs, input_scale);
    const std::span<const double> y_fast = fast.step(s);
    const std::span<const double> y_ref = ref.step(s);
    ASSERT_EQ(y_fast.size(), static_cast<std::size_t>(c.n_outputs));
    for (std::size_t i = 0; i < y_fast.size(); ++i) max_y = std::max(max_y, std::abs(y_fast[i] - y_ref[i]));
    for (std::size_t i = 0; i < ref.state().size(); ++i)
      max_h = std::max(max_h, std::abs(fast.state()[i] - ref.state()[i]));
  }
  EXPECT_LT(max_h, 1e-5) << "n_h " << c.reservoir_size;
  EXPECT_LT(max_y, 1e-5) << "n_h " << c.reservoir_size;
  std::printf("[ info ] n_h=%d n_in=%d: max |h - h_ref| = %.3g, max |y - y_ref| = %.3g over %d steps\n",
              c.reservoir_size, c.n_inputs, max_h, max_y, steps);
}

TEST(Esn, MatchesDoubleReference) {
  EsnConfig c = acrobot_config();
  c.output_scaling = 1.0;  // a readout of order 1 makes the y tolerance meaningful
  expect_matches_reference(c, 5, 5000, 2.0);
  // Odd sizes exercise the padding (n_h not a multiple of 8, n_out of 4).
  c.reservoir_size = 13;
  c.n_inputs = 1;
  c.n_outputs = 5;
  expect_matches_reference(c, 6, 2000, 2.0);
  c.reservoir_size = 1;
  expect_matches_reference(c, 7, 500, 2.0);
}

TEST(Esn, ResetAndDeterminism) {
  const EsnConfig c = acrobot_config();
  const Eigen::VectorXd theta = initial_theta(c, 11);
  Esn a(c), b(c);
  a.set_theta(as_span(theta));
  b.set_theta(as_span(theta));
  rng::Stream in(rng::Key{.run_seed = 3, .purpose = rng::Purpose::kTest});
  std::vector<std::vector<double>> inputs;
  for (int t = 0; t < 100; ++t) inputs.push_back(random_input(in, 4));
  for (const auto& s : inputs) (void)a.step(s);
  a.reset();
  for (const double v : a.state()) EXPECT_EQ(v, 0.0);
  for (const auto& s : inputs) {
    const std::span<const double> ya = a.step(s);
    const std::span<const double> yb = b.step(s);
    for (std::size_t i = 0; i < ya.size(); ++i) EXPECT_EQ(ya[i], yb[i]);  // same bits
  }
}

TEST(Esn, EchoStateProperty) {
  // Two different initial states driven by the same input sequence forget where they started.
  const EsnConfig c = acrobot_config();
  const Eigen::VectorXd theta = initial_theta(c, 21);
  Esn a(c), b(c);
  a.set_theta(as_span(theta));
  b.set_theta(as_span(theta));
  rng::Stream init(rng::Key{.run_seed = 9, .purpose = rng::Purpose::kTest});
  const std::vector<double> h0 = random_input(init, 40, 1.0);
  b.set_state(h0);
  double initial_distance = 0.0;
  for (std::size_t i = 0; i < h0.size(); ++i) initial_distance += (a.state()[i] - b.state()[i]) * (a.state()[i] - b.state()[i]);
  initial_distance = std::sqrt(initial_distance);
  rng::Stream in(rng::Key{.run_seed = 10, .purpose = rng::Purpose::kTest});
  double distance = 0.0;
  for (int t = 0; t < 1000; ++t) {
    const std::vector<double> s = random_input(in, 4);
    (void)a.step(s);
    (void)b.step(s);
    distance = 0.0;
    for (std::size_t i = 0; i < h0.size(); ++i) distance += (a.state()[i] - b.state()[i]) * (a.state()[i] - b.state()[i]);
    distance = std::sqrt(distance);
  }
  std::printf("[ info ] echo state: distance %.3g -> %.3g after 1000 steps\n", initial_distance, distance);
  EXPECT_GT(initial_distance, 1.0);
  EXPECT_LT(distance, 1e-5 * initial_distance);
}

}  // namespace
}  // namespace spsarl::policy

namespace spsarl::policy {
namespace {

Eigen::MatrixXd random_reservoir(Eigen::Index n, double density, std::uint64_t seed) {
  rng::Stream s(rng::Key{.run_seed = seed, .purpose = rng::Purpose::kTest});
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i)
      if (s.uniform() < density) m(i, j) = s.uniform(-0.5, 0.5);
  return m;
}

TEST(SpectralRadius, IterativeMatchesTheFullDecomposition) {
  for (const Eigen::Index n : {30, 120, 260}) {
    for (const double density : {0.7, 0.1}) {
      const Eigen::MatrixXd m = random_reservoir(n, density, static_cast<std::uint64_t>(n));
      const double full = spectral_radius_dense(m);
      EXPECT_NEAR(spectral_radius_iterative(m), full, 1e-8 * full) << "n " << n << " density " << density;
    }
  }
}

TEST(SpectralRadius, IterativeIsBitReproducible) {
  const Eigen::MatrixXd m = random_reservoir(300, 0.05, 4);
  const double a = spectral_radius_iterative(m), b = spectral_radius_iterative(m);
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
}

TEST(SpectralRadius, DenseUpToTheThresholdIterativeAbove) {
  const Eigen::MatrixXd small = random_reservoir(kDenseEigenMaxSize, 0.3, 1);
  const double s = spectral_radius(small), sd = spectral_radius_dense(small);
  EXPECT_EQ(std::memcmp(&s, &sd, sizeof s), 0);  // the paper's configs keep their bits
  const EsnConfig big{.n_inputs = 2, .n_outputs = 3, .reservoir_size = 400, .input_connectivity = 0.5,
                      .reservoir_connectivity = 0.02, .spectral_radius = 0.9};
  const optim::BlockLayout l = esn_layout(big);
  const Eigen::VectorXd theta = initial_theta(big, 3);
  const Eigen::Map<const Eigen::MatrixXd> w_h(theta.data() + l[1].offset, 400, 400);
  EXPECT_NEAR(spectral_radius_dense(w_h), 0.9, 1e-8);
}

// θ_0 of configs below kOwnDenseProductMinSize units (and of sparse ones) keeps the bits it had
// before the large-reservoir initialisation was reworked (row blocks, the own dense product,
// the 300-vector subspace): FNV-1a of θ_0 recorded with the earlier code. A change here changes
// every such run's results.
TEST(InitialTheta, BitsOfSmallAndSparseReservoirsAreUnchanged) {
  struct Case {
    int n;
    double connectivity;
    std::uint64_t fnv;
  };
  for (const Case c : {Case{40, 0.7, 0x8de0ae07e6c3c734}, Case{250, 0.7, 0x75d17cc310eda030},
                       Case{300, 0.7, 0xb993c02a7526447e}, Case{300, 0.05, 0xf4c1cbe33dc00fd7},
                       Case{400, 0.3, 0x9dda4af9d2067a95}, Case{1000, 0.01, 0xf90dffe2e8ddbce4}}) {
    const EsnConfig cfg{.n_inputs = 4, .n_outputs = 3, .reservoir_size = c.n, .input_connectivity = 0.5,
                        .reservoir_connectivity = c.connectivity, .spectral_radius = 0.9};
    const Eigen::VectorXd theta = initial_theta(cfg, 7);
    const std::uint64_t fnv =
        Fnv1a64{}.add(std::as_bytes(std::span<const double>(theta.data(), static_cast<std::size_t>(theta.size())))).value();
    EXPECT_EQ(fnv, c.fnv) << "n " << c.n << " connectivity " << c.connectivity;
  }
}

// The large dense path (own product, 300-vector subspace) against the full decomposition.
TEST(SpectralRadius, LargeDensePathMatchesTheFullDecomposition) {
  const Eigen::Index n = kOwnDenseProductMinSize + 3;  // also a column count that is not a multiple of 4
  const Eigen::MatrixXd m = random_reservoir(n, 0.7, 11);
  const double full = spectral_radius_dense(m);
  const double iterative = spectral_radius_iterative(m);
  EXPECT_NEAR(iterative, full, 1e-8 * full);
  // A block of a larger matrix (leading dimension > rows) gives the same bits.
  Eigen::MatrixXd big = Eigen::MatrixXd::Zero(n + 5, n);
  big.topRows(n) = m;
  const double in_block = spectral_radius_iterative(big.topRows(n));
  EXPECT_EQ(std::memcmp(&in_block, &iterative, sizeof in_block), 0);
}

// Runs `steps` ESN steps of θ from the same inputs; returns outputs and states, concatenated.
std::vector<double> trajectory(const EsnConfig& c, const Eigen::VectorXd& theta, int steps, bool* sparse) {
  Esn esn(c);
  esn.set_theta({theta.data(), static_cast<std::size_t>(theta.size())});
  *sparse = esn.using_sparse();
  esn.reset();
  rng::Stream in(rng::Key{.run_seed = 9, .purpose = rng::Purpose::kTest});
  std::vector<double> s(static_cast<std::size_t>(c.n_inputs)), out;
  for (int t = 0; t < steps; ++t) {
    for (double& x : s) x = in.uniform(-2.0, 2.0);
    for (double y : esn.step(s)) out.push_back(y);
    for (double h : esn.state()) out.push_back(h);
  }
  return out;
}

TEST(EsnKernels, SparseKernelMatchesDense) {
  EsnConfig c{.n_inputs = 3, .n_outputs = 2, .reservoir_size = 150, .input_connectivity = 0.7,
              .reservoir_connectivity = 0.04, .spectral_radius = 1.1, .leaking_rate = 0.3,
              .output_scaling = 1.0};
  Eigen::VectorXd theta = initial_theta(c, 21);
  bool sparse = false;
  c.kernel = EsnKernel::kDense;
  const std::vector<double> dense = trajectory(c, theta, 3000, &sparse);
  EXPECT_FALSE(sparse);
  c.kernel = EsnKernel::kSparse;
  EXPECT_EQ(trajectory(c, theta, 3000, &sparse), dense);  // == : equal values
  EXPECT_TRUE(sparse);
  c.kernel = EsnKernel::kAuto;  // 6 of 150 per row: the measured rule picks sparse
  EXPECT_EQ(trajectory(c, theta, 300, &sparse), std::vector<double>(dense.begin(), dense.begin() + 300 * 152));
  EXPECT_TRUE(sparse);

  // A θ whose W_h outgrew the initial pattern runs dense, with the same values.
  theta[3 * 150 + 1] = 0.01;  // W_h(1, 0) was not in the pattern (or is now changed)
  for (Eigen::Index i = 3 * 150; i < 3 * 150 + 150 * 150; i += 7) theta[i] += 1e-3;
  c.kernel = EsnKernel::kDense;
  const std::vector<double> dense2 = trajectory(c, theta, 500, &sparse);
  c.kernel = EsnKernel::kSparse;
  EXPECT_EQ(trajectory(c, theta, 500, &sparse), dense2);
  EXPECT_FALSE(sparse);
}

TEST(EsnKernels, ParseAndRule) {
  EXPECT_EQ(parse_esn_kernel("sparse"), EsnKernel::kSparse);
  EXPECT_EQ(to_string(parse_esn_kernel("auto")), "auto");
  EXPECT_THROW((void)parse_esn_kernel("Sparse"), std::invalid_argument);  // one spelling
  EXPECT_THROW((void)parse_esn_kernel("csr"), std::invalid_argument);
  EXPECT_FALSE(sparse_kernel_pays(40, 0.05));
  EXPECT_FALSE(sparse_kernel_pays(1000, 0.7));
  EXPECT_TRUE(sparse_kernel_pays(1000, 0.01));
  EXPECT_TRUE(sparse_kernel_pays(1000, 0.2));
  EXPECT_FALSE(sparse_kernel_pays(200, 0.2));
  EXPECT_TRUE(sparse_kernel_pays(200, 0.05));
}

}  // namespace
}  // namespace spsarl::policy
