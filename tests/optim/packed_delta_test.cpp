// Packed δ generation: the 256-signs-per-Philox-call path gives the same δ, θ± and update bits
// as the scalar Stream::rademacher path it replaced (one bit per entry, in entry order).
#include "spsarl/optim/spsa.hpp"

#include "spsarl/rng/keyed.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <vector>

namespace spsarl::optim {
namespace {

// Blocks of odd sizes, so chunks of 256 and words of 64 straddle block boundaries.
BlockLayout odd_layout() {
  return {Block{"W_s", 0, 37, 3}, Block{"W_h", 111, 37, 37}, Block{"W_a", 1480, 3, 37}};
}

Eigen::VectorXd sparse_theta(Eigen::Index n) {
  rng::Stream s(rng::Key{.run_seed = 5, .purpose = rng::Purpose::kTest});
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = s.uniform() < 0.3 ? 0.0 : s.uniform(-0.5, 0.5);
  return v;
}

// The pre-packing reference: one Stream::rademacher call per entry, every block consumed.
Eigen::VectorXd scalar_delta(const Spsa& spsa, const Ask& a, int j) {
  rng::Stream s(rng::Key{.run_seed = spsa.options().seed, .purpose = rng::Purpose::kDelta,
                         .iteration = static_cast<std::uint64_t>(a.k),
                         .direction = static_cast<std::uint64_t>(j)});
  const std::vector<int> active = spsa.active_blocks(a);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(spsa.dimension());
  for (int b = 0; b < spsa.block_count(); ++b) {
    const Block& blk = spsa.layout()[static_cast<std::size_t>(b)];
    const bool on = std::find(active.begin(), active.end(), b) != active.end();
    for (Eigen::Index i = blk.offset; i < blk.offset + blk.size(); ++i) {
      const double r = s.rademacher();
      if (on && spsa.in_pattern(i)) d[i] = r;
    }
  }
  return d;
}

bool same_bits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return a.size() == b.size() &&
         std::memcmp(a.data(), b.data(), sizeof(double) * static_cast<std::size_t>(a.size())) == 0;
}

TEST(BlockStream, AgreesWithTheSequentialStream) {
  const rng::Key k{.run_seed = 3, .purpose = rng::Purpose::kDelta, .iteration = 9, .direction = 2};
  rng::Stream s(k);
  const rng::BlockStream b(k);
  for (std::uint64_t blk = 0; blk < 10; ++blk)
    for (std::uint64_t w : b.block(blk)) EXPECT_EQ(w, s.next_u64());
}

TEST(PackedDelta, SameBitsAsScalarPathForEveryVariantAndSparsity) {
  const BlockLayout layout = odd_layout();
  const Eigen::VectorXd theta = sparse_theta(layout_size(layout));
  for (const Variant v : {Variant::kAll, Variant::kOutput, Variant::kAlternating}) {
    for (const bool keep : {false, true}) {
      SpsaOptions o;
      o.gains = SpsaGains{.l = 0.01, .c = 0.1, .L = 0, .alpha = 0.602, .gamma = 0.101};
      o.variant = v;
      o.directions = 3;
      o.keep_sparsity = keep;
      o.seed = 77;
      const Spsa spsa(o, layout, theta);
      for (std::int64_t k : {0, 1, 2, 1000}) {
        const Ask a = spsa.ask(k);
        Eigen::VectorXd d(spsa.dimension()), plus(spsa.dimension());
        std::vector<double> fp{1.5, -2.0, 0.25}, fm{0.5, 3.0, 0.75};
        Eigen::VectorXd ref_g = Eigen::VectorXd::Zero(spsa.dimension());
        for (int j = 0; j < 3; ++j) {
          const Eigen::VectorXd ref = scalar_delta(spsa, a, j);
          spsa.delta(a, j, d);
          EXPECT_TRUE(same_bits(d, ref)) << "variant " << to_string(v) << " keep " << keep << " k " << k;
          spsa.perturbed(a, j, +1, theta, plus);
          Eigen::VectorXd ref_plus = theta;
          for (Eigen::Index i = 0; i < theta.size(); ++i)
            if (ref[i] != 0.0) ref_plus[i] = theta[i] + a.c_k * ref[i];
          EXPECT_TRUE(same_bits(plus, ref_plus));
          ref_g += ((fp[j] - fm[j]) * (1.0 / (2.0 * a.c_k))) * ref;  // the old accumulation order
        }
        ref_g /= 3.0;
        Eigen::VectorXd g(spsa.dimension());
        spsa.gradient(a, fp, fm, g);
        EXPECT_TRUE(same_bits(g, ref_g));
        // The old tell updated exactly the entries δ is non-zero on.
        const Eigen::VectorXd mask = scalar_delta(spsa, a, 0);
        Eigen::VectorXd updated = theta, ref_updated = theta;
        ASSERT_EQ(spsa.tell(a, fp, fm, updated).status, TellStatus::kUpdated);
        for (Eigen::Index i = 0; i < theta.size(); ++i)
          if (mask[i] != 0.0) ref_updated[i] += a.l_k * ref_g[i];
        EXPECT_TRUE(same_bits(updated, ref_updated));
      }
    }
  }
}

}  // namespace
}  // namespace spsarl::optim
