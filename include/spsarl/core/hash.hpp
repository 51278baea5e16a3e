// FNV-1a 64: the one hash spsarl uses for config hashes, θ hashes (the MPI replica check) and
// checkpoint checksums. Stable across platforms, builds and runs, unlike std::hash.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

namespace spsarl {

/// Incremental FNV-1a 64: feeding the bytes in pieces gives the same value as in one go.
class Fnv1a64 {
 public:
  static constexpr std::uint64_t kOffsetBasis = 0xcbf29ce484222325ull;
  static constexpr std::uint64_t kPrime = 0x100000001b3ull;

  constexpr Fnv1a64& add(std::string_view bytes) noexcept {
    for (const char ch : bytes) mix(static_cast<unsigned char>(ch));
    return *this;
  }
  Fnv1a64& add(std::span<const std::byte> bytes) noexcept {
    for (const std::byte b : bytes) mix(static_cast<unsigned char>(b));
    return *this;
  }
  [[nodiscard]] constexpr std::uint64_t value() const noexcept { return h_; }

 private:
  constexpr void mix(unsigned char b) noexcept {
    h_ ^= b;
    h_ *= kPrime;
  }
  std::uint64_t h_ = kOffsetBasis;
};

/// FNV-1a 64 of `bytes` in one call.
[[nodiscard]] constexpr std::uint64_t fnv1a64(std::string_view bytes) noexcept { return Fnv1a64{}.add(bytes).value(); }

}  // namespace spsarl
