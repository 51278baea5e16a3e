// ordered_gemv (ordered_gemv.hpp). Rows go in tiles of partial sums held in vector registers
// across a block's columns: GCC's generic vectors of 8 floats, one AVX2 register each (two SSE2
// registers in the baseline clone). Each partial sum is a chain of dependent adds, so a tile must
// hold enough independent chains to cover the add latency: 64 rows first, then tiles of 32, 16 and
// 8 for the rest, and the last rows (fewer than 8) in scalar code. Arrays of floats as
// partial sums were kept in memory by GCC, and zeroing them cost a `rep stos` per tile. (No
// function here takes or returns a V8: that would change the ABI between the two clones.)
#include "ordered_gemv.hpp"

#include <algorithm>
#include <cstring>

#include "kernel_clones.hpp"

namespace spsarl::policy::detail {
namespace {

using V8 = float __attribute__((vector_size(32)));
constexpr std::size_t kLanes = 8;

// y[0, 8·Vectors) += the block's sums over columns [j0, j1), operands in the order of Eigen's
// packet code: c = a·x + c, then y = c + y.
template <std::size_t Vectors>
[[gnu::always_inline]] inline void tile(std::size_t lda, std::size_t j0, std::size_t j1, const float* __restrict a,
                                        const float* __restrict x, float* __restrict y) noexcept {
  V8 c[Vectors];
  for (std::size_t v = 0; v < Vectors; ++v) c[v] = V8{};
  for (std::size_t j = j0; j < j1; ++j) {
    const float xj = x[j];
    const V8 xv = {xj, xj, xj, xj, xj, xj, xj, xj};
    const float* __restrict col = a + j * lda;
    for (std::size_t v = 0; v < Vectors; ++v) {
      V8 w;
      std::memcpy(&w, col + v * kLanes, sizeof w);  // an unaligned load
      c[v] = w * xv + c[v];
    }
  }
  for (std::size_t v = 0; v < Vectors; ++v) {
    V8 old;
    std::memcpy(&old, y + v * kLanes, sizeof old);
    old = c[v] + old;
    std::memcpy(y + v * kLanes, &old, sizeof old);
  }
}

// One row (of fewer than 8 left over), as Eigen's scalar tail computes it: per block c = c + a·x,
// then y = y + c, block after block. The blocks' chains are independent, so eight advance together
// (interleaved in one loop; one after the other, the out-of-order window overlapped too few of
// them) and only their additions to y wait for each other. A 2-row readout of 512 units is 32.
[[gnu::always_inline]] inline void row(std::size_t lda, std::size_t cols, std::size_t block, const float* __restrict a,
                                       const float* __restrict x, float* __restrict y) noexcept {
  constexpr std::size_t kChains = 8;
  std::size_t j0 = 0;
  for (; j0 + kChains * block <= cols; j0 += kChains * block) {
    float c[kChains] = {};
    for (std::size_t t = 0; t < block; ++t)
      for (std::size_t k = 0; k < kChains; ++k) {
        const std::size_t j = j0 + k * block + t;
        c[k] = c[k] + a[j * lda] * x[j];
      }
    for (std::size_t k = 0; k < kChains; ++k) *y = *y + c[k];
  }
  for (; j0 < cols; j0 += block) {
    float c = 0.0f;
    for (std::size_t j = j0; j < std::min(j0 + block, cols); ++j) c = c + a[j * lda] * x[j];
    *y = *y + c;
  }
}

}  // namespace

SPSARL_KERNEL_CLONES
void ordered_gemv(std::size_t rows, std::size_t cols, const float* __restrict a, const float* __restrict x,
                  float* __restrict y, Gemv mode) noexcept {
  if (mode == Gemv::kAssign) std::fill(y, y + rows, 0.0f);
  if (cols == 0) return;
  const std::size_t block = gemv_block_columns(rows, cols);
  const std::size_t tiled = rows / 8 * 8;
  for (std::size_t j0 = 0; j0 < cols; j0 += block) {
    const std::size_t j1 = std::min(j0 + block, cols);
    std::size_t i = 0;
    for (; i + 64 <= tiled; i += 64) tile<8>(rows, j0, j1, a + i, x, y + i);
    if (i + 32 <= tiled) tile<4>(rows, j0, j1, a + i, x, y + i), i += 32;
    if (i + 16 <= tiled) tile<2>(rows, j0, j1, a + i, x, y + i), i += 16;
    if (i + 8 <= tiled) tile<1>(rows, j0, j1, a + i, x, y + i), i += 8;
  }
  for (std::size_t i = tiled; i < rows; ++i) row(rows, cols, block, a + i, x, y + i);
}

SPSARL_KERNEL_CLONES
void lane_dot_rows(std::size_t rows, std::size_t cols, const float* __restrict w, const float* __restrict f,
                   float* __restrict y) noexcept {
  for (std::size_t o = 0; o < rows; ++o) {
    const float* __restrict row = w + o * cols;
    V8 acc = {};
    std::size_t j = 0;
    for (; j + kLanes <= cols; j += kLanes) {
      V8 wv, fv;
      std::memcpy(&wv, row + j, sizeof wv);
      std::memcpy(&fv, f + j, sizeof fv);
      acc = wv * fv + acc;
    }
    for (std::size_t k = 0; j < cols; ++j, ++k) acc[k] = row[j] * f[j] + acc[k];
    y[o] = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
  }
}

}  // namespace spsarl::policy::detail
