// Keyed, counter-based randomness (Random123 Philox4x64-10).
//
// Every random number in spsarl is a pure function of a Key: the run seed, what the draw is for
// (Purpose), and the coordinates of the draw (iteration, direction, sign, episode). Nothing is
// carried from one draw to the next, so any MPI rank, a resumed run or a test can recompute any
// draw without replaying the ones before it. That is what makes θ independent of the rank count.
#pragma once

#include <Random123/philox.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>

namespace spsarl::rng {

/// What a stream is used for. Part of the Philox key, so two purposes never share numbers.
enum class Purpose : std::uint64_t {
  kInit = 1,      ///< network initialisation (weights, sparsity pattern)
  kDelta = 2,     ///< SPSA perturbation delta_k
  kEnvReset = 3,  ///< seed of an environment reset
  kAction = 4,    ///< action sampling of a stochastic head
  kExplore = 5,   ///< epsilon-greedy exploration of the TD baselines
  kSchedule = 6,  ///< random block schedules
  kEnvInternal = 7,  ///< an environment's own draws from the seed it was reset with
  /// `spsarl evaluate`: the reset seed and the action stream of evaluation episode i, keyed by
  /// the evaluation seed (experiments/METHOD.md#evaluating-a-trained-policy). Purposes no
  /// training draw uses, so evaluation episodes never repeat a training episode.
  kEvalEnvReset = 8,
  kEvalAction = 9,
  kTest = 99,     ///< tests only
};

/// The coordinates of a draw. Fields a purpose does not use stay 0.
struct Key {
  std::uint64_t run_seed = 0;
  Purpose purpose = Purpose::kTest;
  std::uint64_t iteration = 0;
  std::uint64_t direction = 0;
  std::uint64_t sign = 0;  ///< 0 for θ⁺, 1 for θ⁻, 2 for an evaluation episode
  std::uint64_t episode = 0;
};

/// A stream of random numbers for one Key. Cheap to construct (no state beyond the key and a
/// block counter); satisfies std::uniform_random_bit_generator.
class Stream {
 public:
  using result_type = std::uint64_t;
  using Philox = r123::Philox4x64;

  explicit Stream(const Key& k) noexcept : key_(philox_key(k)), ctr_(philox_ctr(k)) {}

  /// The Philox key and first counter of a Key's stream (block b of the stream is counter
  /// word 3 = b); shared with BlockStream so both read the same numbers.
  static Philox::key_type philox_key(const Key& k) noexcept {
    return {{k.run_seed, (static_cast<std::uint64_t>(k.purpose) << 32) ^ k.sign}};
  }
  static Philox::ctr_type philox_ctr(const Key& k) noexcept { return {{k.iteration, k.direction, k.episode, 0}}; }
  /// A stream keyed by a single seed (for example an environment reset seed).
  Stream(std::uint64_t seed, Purpose purpose) noexcept : Stream(Key{.run_seed = seed, .purpose = purpose}) {}

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  result_type operator()() noexcept { return next_u64(); }

  std::uint64_t next_u64() noexcept {
    if (used_ == 4) refill();
    return out_[used_++];
  }

  /// Uniform on [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  /// Uniform on [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }

  /// Standard normal by Box–Muller. Written out rather than std::normal_distribution so the
  /// numbers do not depend on the standard library's implementation.
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log is finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
    has_spare_ = true;
    return r * std::cos(2.0 * std::numbers::pi * u2);
  }

  /// +1 or -1 with probability 1/2 each, one random bit per call.
  double rademacher() noexcept {
    if (bits_left_ == 0) {
      bits_ = next_u64();
      bits_left_ = 64;
    }
    const double s = (bits_ & 1u) ? 1.0 : -1.0;
    bits_ >>= 1;
    --bits_left_;
    return s;
  }

  /// Uniform integer in [0, n), unbiased (Lemire's multiply-and-reject). n must be > 0.
  std::uint64_t below(std::uint64_t n) noexcept {
    __extension__ using U128 = unsigned __int128;  // GCC/Clang builtin; __extension__ silences -Wpedantic
    for (;;) {
      const U128 m = static_cast<U128>(next_u64()) * n;
      const auto low = static_cast<std::uint64_t>(m);
      if (low >= n || low >= (-n) % n) return static_cast<std::uint64_t>(m >> 64);
    }
  }

 private:
  void refill() noexcept {
    const Philox::ctr_type out = Philox{}(ctr_, key_);
    for (int i = 0; i < 4; ++i) out_[i] = out.v[i];
    ++ctr_.v[3];
    used_ = 0;
  }

  Philox::key_type key_{};
  Philox::ctr_type ctr_{};
  std::uint64_t out_[4] = {0, 0, 0, 0};
  int used_ = 4;
  std::uint64_t bits_ = 0;
  int bits_left_ = 0;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Random access to a Key's stream, one Philox block (four 64-bit words) at a time: block(b)
/// holds words 4b .. 4b+3 of Stream(k). Stream::rademacher reads each word from its least
/// significant bit, so Rademacher draw i of Stream(k) is bit i % 64 of word i / 64: packed δ
/// generation draws 256 signs per Philox call, from any offset, and agrees with the scalar path.
class BlockStream {
 public:
  using Block = std::array<std::uint64_t, 4>;
  explicit BlockStream(const Key& k) noexcept : key_(Stream::philox_key(k)), ctr_(Stream::philox_ctr(k)) {}
  [[nodiscard]] Block block(std::uint64_t b) const noexcept {
    Stream::Philox::ctr_type c = ctr_;
    c.v[3] = b;
    const Stream::Philox::ctr_type out = Stream::Philox{}(c, key_);
    return {out.v[0], out.v[1], out.v[2], out.v[3]};
  }

 private:
  Stream::Philox::key_type key_;
  Stream::Philox::ctr_type ctr_;
};

/// A 64-bit seed derived from a key: the first number of its stream. Used to hand an
/// environment its reset seed.
inline std::uint64_t derive_seed(const Key& k) noexcept { return Stream(k).next_u64(); }

}  // namespace spsarl::rng
