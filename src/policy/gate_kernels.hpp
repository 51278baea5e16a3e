// Coefficient-wise kernels of the gru, lstm and mlp cores (cores.cpp): each gate update is one
// fused loop over the hidden units, compiled for AVX2 and the baseline ISA (kernel_clones.hpp).
//
// Fused, because the same updates written as Eigen expressions run one pass per operator over
// short segments, and at 32 units those passes cost as much as the matrix products themselves.
// The arithmetic is the expressions' own, operation for operation, so the cores compute the same
// bits as they did as Eigen expressions (CTest policy.gate_kernels_match_eigen checks that).
#pragma once

#include <cmath>
#include <cstddef>

namespace spsarl::policy::detail {

/// tanh(a) by the rational approximation of Eigen 3.4's vectorised float tanh, as built without
/// FMA (the portable build): a is clamped to ±7.905311 (where the approximation reaches ±1 in
/// float), |a| < 4e-4 returns a, and otherwise a degree-13 odd numerator over a degree-6 even
/// denominator, Horner's scheme with separate multiplies and adds. NaN propagates.
inline float rational_tanh(float a) noexcept {
  constexpr float kClamp = 7.90531110763549805f;
  // Two selects, not nested ones: a comparison under a condition would keep GCC from
  // vectorising (it may not speculate a comparison that can raise an FP exception).
  const float upper = a > kClamp ? kClamp : a;
  const float x = upper < -kClamp ? -kClamp : upper;
  const float x2 = x * x;
  float p = x2 * -2.76076847742355e-16f + 2.00018790482477e-13f;
  p = x2 * p + -8.60467152213735e-11f;
  p = x2 * p + 5.12229709037114e-08f;
  p = x2 * p + 1.48572235717979e-05f;
  p = x2 * p + 6.37261928875436e-04f;
  p = x2 * p + 4.89352455891786e-03f;
  p = x * p;
  float q = x2 * 1.19825839466702e-06f + 1.18534705686654e-04f;
  q = x2 * q + 2.26843463243900e-03f;
  q = x2 * q + 4.89352518554385e-03f;
  const float ratio = p / q;  // computed on every path, so the select below is branch-free
  return std::fabs(a) < 0.0004f ? x : ratio;
}

/// σ(v) = (1 + tanh(v/2)) / 2 on the same approximation.
inline float rational_sigmoid(float v) noexcept { return 0.5f * (rational_tanh(0.5f * v) + 1.0f); }

/// PyTorch's GRU update of n units from gx = W_x x (3n, without the bias), the bias b (3n) and
/// gh = W_h h (3n), gate order z, r, n:
///   z = σ(gx_z + b_z + gh_z), r = σ(gx_r + b_r + gh_r), n = tanh(gx_n + b_n + r ⊙ gh_n),
///   h' = (1 − z) ⊙ n + z ⊙ h.
/// `act` (2n) is scratch for z and r.
void gru_gates(std::size_t n, const float* gx, const float* b, const float* gh, float* act, float* h) noexcept;

/// The LSTM update of n units from g = W_x x + b + W_h h (4n, PyTorch's gate order i, f, g, o):
///   c' = σ(g_f) ⊙ c + σ(g_i) ⊙ tanh(g_g), h' = σ(g_o) ⊙ tanh(c').
/// `act` (4n) is scratch for the gate activations.
void lstm_gates(std::size_t n, const float* g, float* act, float* c, float* h) noexcept;

/// h = tanh(h + b) over n units: an MLP layer after its product.
void bias_tanh(std::size_t n, const float* b, float* h) noexcept;

}  // namespace spsarl::policy::detail
