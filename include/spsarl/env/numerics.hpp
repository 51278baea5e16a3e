// Floating-point helpers that make the C++ environments reproduce Gymnasium's NumPy/Python
// arithmetic bit for bit (tests/data/README.md lists what that takes).
#pragma once

namespace spsarl::env::numerics {

/// `x ** 2` as Python floats and NumPy float64 scalars compute it: glibc `pow(x, 2.0)`, which
/// differs from `x * x` by 1 ulp for a few inputs. Defined out of line and called through a
/// pointer the compiler cannot see through, because GCC folds `std::pow(x, 2.0)` into `x * x`.
[[nodiscard]] double py_square(double x) noexcept;

/// `pow(x, y)` of glibc, unfoldable for the same reason (Python's `math.pow`).
[[nodiscard]] double py_pow(double x, double y) noexcept;

/// Rounds to float32 and back (`np.float32(x)`). The empty asm makes the float value live in a
/// register, so the rounding cannot be dropped: GCC 12's SLP vectorizer was measured to lose
/// the rounding of two adjacent `(double)(float)` stores, and this inline code is compiled in
/// every translation unit that includes an environment, not only in src/env with
/// -fno-tree-slp-vectorize.
[[nodiscard]] inline double round_f32(double x) noexcept {
  float f = static_cast<float>(x);
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
  asm("" : "+x"(f));
#else
  volatile float v = f;
  f = v;
#endif
  return static_cast<double>(f);
}

/// `min(max(x, lo), hi)` with Python's argument order: NaN passes through unchanged.
[[nodiscard]] constexpr double py_clip(double x, double lo, double hi) noexcept {
  const double y = (lo > x) ? lo : x;
  return (hi < y) ? hi : y;
}

}  // namespace spsarl::env::numerics
