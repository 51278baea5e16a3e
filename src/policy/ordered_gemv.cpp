// ordered_gemv (ordered_gemv.hpp): rows in tiles of partial sums that GCC keeps in vector registers
// across a block's columns. Each partial sum is a chain of dependent adds, so a tile must hold
// enough independent chains to cover the add latency: 64 rows (8 AVX2 registers) first, then
// tiles of 32, 16 and 8 for the rest, and the last few rows on memory.
#include "ordered_gemv.hpp"

#include <algorithm>

#include "kernel_clones.hpp"

namespace spsarl::policy::detail {
namespace {

constexpr std::size_t kTile = 64;

// y[0, len) += the block's sums (operands in the order of Eigen's packet code) of columns [j0, j1) for rows starting at
// `a`.
template <std::size_t Len>
[[gnu::always_inline]] inline void tile(std::size_t len, std::size_t lda, std::size_t j0, std::size_t j1,
                                        const float* __restrict a, const float* __restrict x,
                                        float* __restrict y) noexcept {
  const std::size_t n = Len == 0 ? len : Len;
  float c[kTile] = {};
  for (std::size_t j = j0; j < j1; ++j) {
    const float xj = x[j];
    const float* __restrict col = a + j * lda;
    for (std::size_t k = 0; k < n; ++k) c[k] = col[k] * xj + c[k];
  }
  for (std::size_t k = 0; k < n; ++k) y[k] = c[k] + y[k];
}

}  // namespace

SPSARL_KERNEL_CLONES
void ordered_gemv(std::size_t rows, std::size_t cols, const float* __restrict a, const float* __restrict x,
                  float* __restrict y, Gemv mode) noexcept {
  if (mode == Gemv::kAssign) std::fill(y, y + rows, 0.0f);
  if (cols == 0) return;
  const std::size_t block = gemv_block_columns(rows, cols);
  for (std::size_t j0 = 0; j0 < cols; j0 += block) {
    const std::size_t j1 = std::min(j0 + block, cols);
    std::size_t i = 0;
    for (; i + kTile <= rows; i += kTile) tile<kTile>(kTile, rows, j0, j1, a + i, x, y + i);
    if (i + 32 <= rows) tile<32>(32, rows, j0, j1, a + i, x, y + i), i += 32;
    if (i + 16 <= rows) tile<16>(16, rows, j0, j1, a + i, x, y + i), i += 16;
    if (i + 8 <= rows) tile<8>(8, rows, j0, j1, a + i, x, y + i), i += 8;
    if (i < rows) tile<0>(rows - i, rows, j0, j1, a + i, x, y + i);
  }
}

}  // namespace spsarl::policy::detail
