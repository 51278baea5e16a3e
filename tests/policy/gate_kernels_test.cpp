// Tests of the gru, lstm and mlp cores' kernels (src/policy/gate_kernels.hpp, ordered_gemv.hpp):
// bit for bit against the Eigen expressions those cores ran before the kernels existed (so the
// logs made then keep their bits), and ordered_gemv and lane_dot_rows against scalar loops of
// their documented orders.
#include "policy/gate_kernels.hpp"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "policy/ordered_gemv.hpp"
#include "spsarl/rng/keyed.hpp"

namespace spsarl::policy::detail {
namespace {

std::uint32_t bits(float v) { return std::bit_cast<std::uint32_t>(v); }

// The first index at which two float arrays differ in their bits, or -1.
Eigen::Index first_difference(const Eigen::ArrayXf& a, const Eigen::ArrayXf& b) {
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (bits(a[i]) != bits(b[i])) return i;
  return -1;
}

Eigen::ArrayXf uniform(Eigen::Index n, float lo, float hi, std::uint64_t seed) {
  rng::Stream s(rng::Key{.run_seed = seed});
  Eigen::ArrayXf a(n);
  for (float& v : a) v = static_cast<float>(s.uniform(lo, hi));
  return a;
}

// The old expressions' σ: 0.5 (tanh(v / 2) + 1) on Eigen's packet tanh.
template <class Expr>
auto eigen_sigmoid(const Expr& v) {
  return 0.5f * ((0.5f * v).tanh() + 1.0f);
}

TEST(GateKernels, RationalTanhIsEigensFloatTanhBitForBit) {
  // Every float in [-10, 10] at a spacing of 1e-4, the clamp and small-argument edges, signed
  // zeros and infinities.
  std::vector<float> xs;
  for (int k = -100000; k <= 100000; ++k) xs.push_back(static_cast<float>(k) * 1e-4f);
  for (float edge : {7.90531110763549805f, 0.0004f, 1e-30f, 0.0f, std::numeric_limits<float>::infinity(),
                     std::numeric_limits<float>::denorm_min(), 3e38f})
    for (float v : {edge, std::nextafter(edge, 0.0f), std::nextafter(edge, std::numeric_limits<float>::infinity())})
      xs.insert(xs.end(), {v, -v});
  const Eigen::ArrayXf x = Eigen::Map<const Eigen::ArrayXf>(xs.data(), static_cast<Eigen::Index>(xs.size()));
  const Eigen::ArrayXf want = x.tanh();
  Eigen::ArrayXf got(x.size());
  for (Eigen::Index i = 0; i < x.size(); ++i) got[i] = rational_tanh(x[i]);
  const Eigen::Index at = first_difference(got, want);
  EXPECT_EQ(at, -1) << "x = " << x[std::max<Eigen::Index>(at, 0)];
  EXPECT_TRUE(std::isnan(rational_tanh(std::numeric_limits<float>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(rational_sigmoid(std::numeric_limits<float>::quiet_NaN())));
}

// Sizes that leave every tail: none, a partial SSE packet, a partial AVX2 register, several.
const std::vector<Eigen::Index> kUnits = {1, 3, 4, 8, 13, 32, 37, 100};

TEST(GateKernels, GruGatesMatchTheEigenExpressions) {
  for (const Eigen::Index n : kUnits) {
    const Eigen::ArrayXf gx = uniform(3 * n, -4, 4, 1), b = uniform(3 * n, -1, 1, 2), gh = uniform(3 * n, -4, 4, 3);
    const Eigen::ArrayXf h0 = uniform(n, -1, 1, 4);
    const Eigen::ArrayXf g = gx + b;
    const Eigen::ArrayXf z = eigen_sigmoid(g.head(n) + gh.head(n));
    const Eigen::ArrayXf r = eigen_sigmoid(g.segment(n, n) + gh.segment(n, n));
    const Eigen::ArrayXf cand = (g.tail(n) + r * gh.tail(n)).tanh();
    const Eigen::ArrayXf want = (1.0f - z) * cand + z * h0;
    Eigen::ArrayXf h = h0, act(2 * n);
    gru_gates(static_cast<std::size_t>(n), gx.data(), b.data(), gh.data(), act.data(), h.data());
    EXPECT_EQ(first_difference(h, want), -1) << "n = " << n;
  }
}

TEST(GateKernels, LstmGatesMatchTheEigenExpressions) {
  for (const Eigen::Index n : kUnits) {
    const Eigen::ArrayXf g = uniform(4 * n, -4, 4, 5), c0 = uniform(n, -2, 2, 6);
    const Eigen::ArrayXf c_want =
        eigen_sigmoid(g.segment(n, n)) * c0 + eigen_sigmoid(g.head(n)) * g.segment(2 * n, n).tanh();
    const Eigen::ArrayXf h_want = eigen_sigmoid(g.tail(n)) * c_want.tanh();
    Eigen::ArrayXf c = c0, h = Eigen::ArrayXf::Zero(n), act(4 * n);
    lstm_gates(static_cast<std::size_t>(n), g.data(), act.data(), c.data(), h.data());
    EXPECT_EQ(first_difference(c, c_want), -1) << "n = " << n;
    EXPECT_EQ(first_difference(h, h_want), -1) << "n = " << n;
  }
}

TEST(GateKernels, BiasTanhMatchesTheEigenExpression) {
  for (const Eigen::Index n : kUnits) {
    const Eigen::ArrayXf pre = uniform(n, -6, 6, 7), b = uniform(n, -1, 1, 8);
    const Eigen::ArrayXf want = (pre + b).tanh();
    Eigen::ArrayXf h = pre;
    bias_tanh(static_cast<std::size_t>(n), b.data(), h.data());
    EXPECT_EQ(first_difference(h, want), -1) << "n = " << n;
  }
}

// The documented order in plain scalar code: blocks of gemv_block_columns columns, a chain from
// zero within a block, added to y block after block.
Eigen::ArrayXf reference_gemv(const Eigen::MatrixXf& a, const Eigen::VectorXf& x, Eigen::ArrayXf y, Gemv mode) {
  if (mode == Gemv::kAssign) y.setZero();
  const auto rows = static_cast<std::size_t>(a.rows()), cols = static_cast<std::size_t>(a.cols());
  const std::size_t block = gemv_block_columns(rows, cols);
  for (std::size_t j0 = 0; j0 < cols; j0 += block)
    for (std::size_t i = 0; i < rows; ++i) {
      float c = 0.0f;
      for (std::size_t j = j0; j < std::min(j0 + block, cols); ++j)
        c = a(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) * x[static_cast<Eigen::Index>(j)] + c;
      y[static_cast<Eigen::Index>(i)] = c + y[static_cast<Eigen::Index>(i)];
    }
  return y;
}

TEST(OrderedGemv, IsEigensColumnMajorProductBitForBit) {
  // Rows across every tile and tail (2: a readout); columns below, at and above the 128 where blocking starts,
  // and rows on both sides of the 8000 (32000 bytes) that shortens the blocks.
  for (const Eigen::Index rows : {2, 3, 7, 8, 10, 33, 96, 100, 200, 1537, 8000, 8003})
    for (const Eigen::Index cols : {1, 4, 5, 31, 127, 128, 129, 300, 513}) {
      if (rows * cols > 2'000'000) continue;
      const Eigen::MatrixXf a = uniform(rows * cols, -1, 1, 9).matrix().reshaped(rows, cols);
      const Eigen::VectorXf x = uniform(cols, -2, 2, 10).matrix();
      const Eigen::VectorXf y0 = uniform(rows, -3, 3, 11).matrix();
      Eigen::VectorXf want = y0, got = y0;
      want.noalias() = a * x;
      ordered_gemv(static_cast<std::size_t>(rows), static_cast<std::size_t>(cols), a.data(), x.data(), got.data(),
                   Gemv::kAssign);
      EXPECT_EQ(first_difference(got.array(), want.array()), -1) << rows << " x " << cols << " assign";
      EXPECT_EQ(first_difference(got.array(), reference_gemv(a, x, y0.array(), Gemv::kAssign)), -1);
      want = y0, got = y0;
      want.noalias() += a * x;
      ordered_gemv(static_cast<std::size_t>(rows), static_cast<std::size_t>(cols), a.data(), x.data(), got.data(),
                   Gemv::kAccumulate);
      EXPECT_EQ(first_difference(got.array(), want.array()), -1) << rows << " x " << cols << " accumulate";
      EXPECT_EQ(first_difference(got.array(), reference_gemv(a, x, y0.array(), Gemv::kAccumulate)), -1);
    }
}

TEST(LaneDotRows, SumsInItsDocumentedOrder) {
  for (const std::size_t rows : {1, 2, 5})
    for (const std::size_t cols : {1, 7, 8, 9, 33, 128, 513}) {
      const Eigen::ArrayXf w = uniform(static_cast<Eigen::Index>(rows * cols), -1, 1, 12);
      const Eigen::ArrayXf f = uniform(static_cast<Eigen::Index>(cols), -2, 2, 13);
      Eigen::ArrayXf got(static_cast<Eigen::Index>(rows)), want(static_cast<Eigen::Index>(rows));
      lane_dot_rows(rows, cols, w.data(), f.data(), got.data());
      for (std::size_t o = 0; o < rows; ++o) {
        float a[8] = {};
        for (std::size_t j = 0; j < cols; ++j)
          a[j % 8] = w[static_cast<Eigen::Index>(o * cols + j)] * f[static_cast<Eigen::Index>(j)] + a[j % 8];
        want[static_cast<Eigen::Index>(o)] = ((a[0] + a[4]) + (a[1] + a[5])) + ((a[2] + a[6]) + (a[3] + a[7]));
      }
      EXPECT_EQ(first_difference(got, want), -1) << rows << " x " << cols;
    }
}

TEST(OrderedGemv, PropagatesNaN) {
  Eigen::MatrixXf a = Eigen::MatrixXf::Ones(40, 3);
  a(17, 1) = std::numeric_limits<float>::quiet_NaN();
  const Eigen::VectorXf x = Eigen::VectorXf::Ones(3);
  Eigen::VectorXf y(40);
  ordered_gemv(40, 3, a.data(), x.data(), y.data(), Gemv::kAssign);
  EXPECT_TRUE(std::isnan(y[17]));
  EXPECT_EQ(y[16], 3.0f);
}

}  // namespace
}  // namespace spsarl::policy::detail
