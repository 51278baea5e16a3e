// Tests of the action heads: parsing, env matching, greedy ties, softmax sampling (chi-square),
// Gaussian sampling (moments, clipping), the deterministic continuous head and the density helpers.
#include "spsarl/policy/head.hpp"

#include "fake_env.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <span>
#include <stdexcept>

namespace spsarl::policy {
namespace {

using testing::FakeEnv;

rng::Stream test_stream(std::uint64_t seed) {
  return rng::Stream(rng::Key{.run_seed = seed, .purpose = rng::Purpose::kTest});
}

TEST(Head, Parse) {
  EXPECT_EQ(parse_head_kind("greedy"), HeadKind::kGreedy);
  EXPECT_EQ(parse_head_kind("softmax"), HeadKind::kSoftmax);
  EXPECT_EQ(parse_head_kind("gaussian"), HeadKind::kGaussian);
  EXPECT_EQ(parse_head_kind("deterministic"), HeadKind::kDeterministic);
  EXPECT_THROW((void)parse_head_kind("Greedy"), std::invalid_argument);
  EXPECT_THROW((void)parse_head_kind("mean"), std::invalid_argument);
  EXPECT_THROW((void)parse_head_kind(""), std::invalid_argument);
  for (const HeadKind k :
       {HeadKind::kGreedy, HeadKind::kSoftmax, HeadKind::kGaussian, HeadKind::kDeterministic})
    EXPECT_EQ(parse_head_kind(to_string(k)), k);
  EXPECT_TRUE(is_continuous(HeadKind::kGaussian));
  EXPECT_TRUE(is_continuous(HeadKind::kDeterministic));
  EXPECT_FALSE(is_continuous(HeadKind::kGreedy));
  EXPECT_FALSE(is_continuous(HeadKind::kSoftmax));
}

TEST(Head, OutputsAndEnvMismatch) {
  const FakeEnv discrete(env::ActionType::kDiscrete), continuous(env::ActionType::kContinuous);
  EXPECT_EQ(head_outputs(HeadKind::kGreedy, discrete), 3);
  EXPECT_EQ(head_outputs(HeadKind::kSoftmax, discrete), 3);
  EXPECT_EQ(head_outputs(HeadKind::kGaussian, continuous), 2);
  EXPECT_THROW((void)head_outputs(HeadKind::kGaussian, discrete), std::invalid_argument);
  EXPECT_THROW((void)head_outputs(HeadKind::kGreedy, continuous), std::invalid_argument);
  EXPECT_THROW(check_head_env(HeadKind::kSoftmax, continuous), std::invalid_argument);
  EXPECT_EQ(head_outputs(HeadKind::kDeterministic, continuous), 1);  // the means only
  EXPECT_THROW((void)head_outputs(HeadKind::kDeterministic, discrete), std::invalid_argument);
}

TEST(Head, DeterministicIsClippedMean) {
  const std::array low{-1.0, -2.0}, high{1.0, 0.5};
  std::array<double, 2> a{};
  deterministic_action(std::array{0.3, -0.7}, low, high, a);
  EXPECT_EQ(a[0], 0.3);
  EXPECT_EQ(a[1], -0.7);
  deterministic_action(std::array{1.5, -9.0}, low, high, a);
  EXPECT_EQ(a[0], 1.0);
  EXPECT_EQ(a[1], -2.0);
  deterministic_action(std::array{-1.0000001, 0.5000001}, low, high, a);
  EXPECT_EQ(a[0], -1.0);
  EXPECT_EQ(a[1], 0.5);
  // Only action.size() entries are written: a one-dimensional action ignores the rest of y.
  std::array<double, 2> b{7.0, 7.0};
  deterministic_action(std::array{0.25, 3.0}, low, high, std::span<double>(b.data(), 1));
  EXPECT_EQ(b[0], 0.25);
  EXPECT_EQ(b[1], 7.0);
}

// With the same means, the deterministic action is the Gaussian head's action as sd -> 0.
TEST(Head, DeterministicIsGaussianWithoutNoise) {
  const std::array low{-1.0}, high{1.0};
  rng::Stream s = test_stream(3);
  for (const double mean : {-1.7, -0.4, 0.0, 0.8, 2.5}) {
    std::array<double, 1> d{}, g{};
    deterministic_action(std::array{mean}, low, high, d);
    gaussian_action(std::array{mean, -60.0}, low, high, s, g);  // softplus(-60) ~ 1e-26
    EXPECT_NEAR(d[0], g[0], 1e-20) << mean;
  }
}

TEST(Head, GreedyArgmaxLowestTie) {
  EXPECT_EQ(greedy_action(std::array{0.1, 0.7, -2.0}), 1);
  EXPECT_EQ(greedy_action(std::array{0.5, 0.5, 0.5}), 0);
  EXPECT_EQ(greedy_action(std::array{-1.0, 2.0, 2.0}), 1);
  EXPECT_EQ(greedy_action(std::array{3.0}), 0);
}

TEST(Head, SoftmaxStable) {
  std::array<double, 3> p{};
  softmax_probabilities(std::array{1000.0, 1000.0, -1000.0}, p);
  EXPECT_DOUBLE_EQ(p[0], 0.5);
  EXPECT_DOUBLE_EQ(p[1], 0.5);
  EXPECT_EQ(p[2], 0.0);
  rng::Stream s = test_stream(1);
  for (int i = 0; i < 1000; ++i) {
    const int a = softmax_action(std::array{800.0, -800.0, 799.0}, s);
    EXPECT_TRUE(a == 0 || a == 2);
  }
}

TEST(Head, SoftmaxMatchesDistributionChiSquare) {
  const std::array y{0.5, -1.0, 1.2};
  std::array<double, 3> p{};
  softmax_probabilities(y, p);
  EXPECT_NEAR(p[0] + p[1] + p[2], 1.0, 1e-15);
  constexpr int kSamples = 200000;
  std::array<int, 3> counts{};
  rng::Stream s = test_stream(2024);
  for (int i = 0; i < kSamples; ++i) ++counts[static_cast<std::size_t>(softmax_action(y, s))];
  double chi2 = 0.0;
  for (std::size_t i = 0; i < 3; ++i) {
    const double expected = kSamples * p[i];
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  // 2 degrees of freedom: P(chi2 > 13.82) = 0.001. The seed is fixed, so this is deterministic.
  EXPECT_LT(chi2, 13.82);
}

TEST(Head, SoftmaxLongOutputs) {
  // More actions than the stack cache: the recomputing path samples the same distribution.
  std::array<double, 20> y{};
  for (std::size_t i = 0; i < y.size(); ++i) y[i] = 0.1 * static_cast<double>(i);
  std::array<double, 20> p{};
  softmax_probabilities(y, p);
  constexpr int kSamples = 200000;
  std::array<int, 20> counts{};
  rng::Stream s = test_stream(31);
  for (int i = 0; i < kSamples; ++i) ++counts[static_cast<std::size_t>(softmax_action(y, s))];
  double chi2 = 0.0;
  for (std::size_t i = 0; i < y.size(); ++i) {
    const double expected = kSamples * p[i];
    chi2 += (counts[i] - expected) * (counts[i] - expected) / expected;
  }
  EXPECT_LT(chi2, 43.82);  // 19 degrees of freedom, p = 0.001
}

TEST(Head, SoftplusStable) {
  EXPECT_NEAR(softplus(0.0), std::log(2.0), 1e-15);
  EXPECT_DOUBLE_EQ(softplus(1000.0), 1000.0);
  EXPECT_GT(softplus(-700.0), 0.0);
  EXPECT_NEAR(softplus(-30.0), std::exp(-30.0), 1e-25);
  EXPECT_NEAR(softplus(2.0), std::log1p(std::exp(2.0)), 1e-15);
}

TEST(Head, GaussianParamsNoSoftmax) {
  const std::array y{0.3, -0.7, 1.5, -2.0};  // n_a = 2
  const GaussianParams p0 = gaussian_params(y, 0), p1 = gaussian_params(y, 1);
  EXPECT_EQ(p0.mean, 0.3);
  EXPECT_EQ(p1.mean, -0.7);
  EXPECT_DOUBLE_EQ(p0.sd, softplus(1.5));
  EXPECT_DOUBLE_EQ(p1.sd, softplus(-2.0));
}

TEST(Head, GaussianMoments) {
  const double sd = 0.2, mean = 0.3;
  const double raw_sd = std::log(std::expm1(sd));  // softplus^-1
  const std::array y{mean, raw_sd};
  const std::array low{-100.0}, high{100.0};
  constexpr int kSamples = 200000;
  rng::Stream s = test_stream(77);
  double sum = 0.0, sum2 = 0.0;
  std::array<double, 1> a{};
  for (int i = 0; i < kSamples; ++i) {
    gaussian_action(y, low, high, s, a);
    sum += a[0];
    sum2 += a[0] * a[0];
  }
  const double m = sum / kSamples;
  const double v = sum2 / kSamples - m * m;
  EXPECT_NEAR(m, mean, 4.0 * sd / std::sqrt(kSamples));
  // The sample sd has a standard error of about sd / sqrt(2N).
  EXPECT_NEAR(std::sqrt(v), sd, 4.0 * sd / std::sqrt(2.0 * kSamples));
}

TEST(Head, GaussianClipping) {
  const double mean = 0.9, sd = 0.5;
  const std::array y{mean, std::log(std::expm1(sd))};
  const std::array low{-1.0}, high{1.0};
  constexpr int kSamples = 100000;
  rng::Stream s = test_stream(5);
  int at_high = 0;
  std::array<double, 1> a{};
  for (int i = 0; i < kSamples; ++i) {
    gaussian_action(y, low, high, s, a);
    ASSERT_GE(a[0], -1.0);
    ASSERT_LE(a[0], 1.0);
    at_high += a[0] == 1.0;
  }
  const double p_high = 1.0 - gaussian_cdf(1.0, mean, sd);
  EXPECT_NEAR(static_cast<double>(at_high) / kSamples, p_high, 4.0 * std::sqrt(p_high * (1 - p_high) / kSamples));
}

TEST(Head, GaussianDensity) {
  EXPECT_NEAR(gaussian_pdf(0.0, 0.0, 1.0), 0.3989422804014327, 1e-15);
  EXPECT_NEAR(gaussian_pdf(1.5, 0.5, 2.0), 0.17603266338214976, 1e-15);
  EXPECT_NEAR(gaussian_cdf(0.0, 0.0, 1.0), 0.5, 1e-15);
  EXPECT_NEAR(gaussian_cdf(1.96, 0.0, 1.0), 0.9750021048517795, 1e-12);
  // The density integrates to one (midpoint rule over ±8 sd).
  double integral = 0.0;
  const double h = 1e-3;
  for (double x = -8.0 + h / 2; x < 8.0; x += h) integral += gaussian_pdf(x, 0.0, 1.0) * h;
  EXPECT_NEAR(integral, 1.0, 1e-9);
}

}  // namespace
}  // namespace spsarl::policy
