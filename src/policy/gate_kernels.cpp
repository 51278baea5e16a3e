// The fused gate loops of gate_kernels.hpp. __restrict spares GCC the alias checks, so each loop
// vectorises whole: 4 units per SSE2 register, 8 per AVX2 register.
#include "gate_kernels.hpp"

#include "kernel_clones.hpp"

namespace spsarl::policy::detail {

// Two passes: z and r for every unit into the scratch `act`, then n and h'. In one fused pass, r's
// tanh feeding n's bounded the loop by latency at 32 units; the first pass has the two
// independent tanh of every unit in flight (measured: 310 ns a step at 32 units, against 273).
SPSARL_KERNEL_CLONES
void gru_gates(std::size_t n, const float* __restrict gx, const float* __restrict b, const float* __restrict gh,
               float* __restrict act, float* __restrict h) noexcept {
  for (std::size_t i = 0; i < 2 * n; ++i) act[i] = rational_sigmoid((gx[i] + b[i]) + gh[i]);
  for (std::size_t i = 0; i < n; ++i) {
    const float z = act[i];
    const float cand = rational_tanh((gx[2 * n + i] + b[2 * n + i]) + act[n + i] * gh[2 * n + i]);
    h[i] = (1.0f - z) * cand + z * h[i];
  }
}

// Two passes, as for the GRU: the four independent gate activations of every unit into `act`,
// then c' and h', whose tanh depends on c'.
SPSARL_KERNEL_CLONES
void lstm_gates(std::size_t n, const float* __restrict g, float* __restrict act, float* __restrict c,
                float* __restrict h) noexcept {
  for (std::size_t i = 0; i < 2 * n; ++i) act[i] = rational_sigmoid(g[i]);
  for (std::size_t i = 2 * n; i < 3 * n; ++i) act[i] = rational_tanh(g[i]);
  for (std::size_t i = 3 * n; i < 4 * n; ++i) act[i] = rational_sigmoid(g[i]);
  for (std::size_t i = 0; i < n; ++i) {
    const float c_new = act[n + i] * c[i] + act[i] * act[2 * n + i];
    c[i] = c_new;
    h[i] = act[3 * n + i] * rational_tanh(c_new);
  }
}

SPSARL_KERNEL_CLONES
void bias_tanh(std::size_t n, const float* __restrict b, float* __restrict h) noexcept {
  for (std::size_t i = 0; i < n; ++i) h[i] = rational_tanh(h[i] + b[i]);
}

}  // namespace spsarl::policy::detail
