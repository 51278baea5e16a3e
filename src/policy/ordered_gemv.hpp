// The float matrix-vector product of the gru, lstm and mlp cores, in a fixed summation order that
// does not depend on the ISA: the order of Eigen 3.4's column-major product kernel, which those
// cores used before this kernel existed, so every log they made keeps its bits.
//
// The order, per row i of the rows × cols column-major A:
//   - columns are taken in blocks: all of them when cols < 128, otherwise 16 at a time (4 when a
//     column is 32000 bytes or longer);
//   - within a block, c = 0, then c = c + A(i, j) x_j for j in increasing order;
//   - y_i = y_i + c, block after block, from y_i = 0 (assign) or the y_i given (accumulate).
// Rows are independent chains, so the kernel runs many rows per vector register (8 with AVX2, 4
// with SSE2: kernel_clones.hpp) without changing any row's order.
#pragma once

#include <cstddef>

namespace spsarl::policy::detail {

enum class Gemv { kAssign, kAccumulate };

/// y = A x (kAssign) or y = y + A x (kAccumulate), A column-major with leading dimension `rows`.
void ordered_gemv(std::size_t rows, std::size_t cols, const float* a, const float* x, float* y, Gemv mode) noexcept;

/// y_o = Σ_j W(o, j) f_j for every row o of a row-major W (rows × cols, leading dimension cols),
/// in a second fixed order, made for readouts (a few rows, many columns): 8 partial sums, the
/// entry j going to partial sum j mod 8 (a = W(o, j) f_j + a, j increasing), added at the end as
/// ((a0 + a4) + (a1 + a5)) + ((a2 + a6) + (a3 + a7)). Eight independent chains, where the order
/// above has one per row.
void lane_dot_rows(std::size_t rows, std::size_t cols, const float* w, const float* f, float* y) noexcept;

/// Columns per block of the summation order above.
[[nodiscard]] constexpr std::size_t gemv_block_columns(std::size_t rows, std::size_t cols) noexcept {
  if (cols < 128) return cols;
  return rows * sizeof(float) < 32000 ? 16 : 4;
}

}  // namespace spsarl::policy::detail
