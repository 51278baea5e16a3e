// Prints a 64-bit digest of the gru, lstm and mlp kernels' outputs (src/policy/gate_kernels.hpp,
// ordered_gemv.hpp) on keyed random inputs of many sizes. Built twice by tests/policy/tests.cmake,
// with the AVX2 kernel clones and as plain baseline-ISA code, so CTest can check that the ISA the
// loader picks never changes a bit.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "policy/gate_kernels.hpp"
#include "policy/ordered_gemv.hpp"
#include "spsarl/rng/keyed.hpp"

namespace {

using namespace spsarl;

std::uint64_t digest = 0xcbf29ce484222325ull;

void mix(const std::vector<float>& v) {
  for (const float x : v) {
    std::uint32_t b;
    std::memcpy(&b, &x, sizeof b);
    digest = (digest ^ b) * 0x100000001b3ull;
  }
}

std::vector<float> uniform(std::size_t n, double lo, double hi, rng::Stream& s) {
  std::vector<float> v(n);
  for (float& x : v) x = static_cast<float>(s.uniform(lo, hi));
  return v;
}

}  // namespace

int main() {
  using policy::detail::Gemv;
  rng::Stream s(rng::Key{.run_seed = 11});
  for (const std::size_t n : {1, 3, 8, 13, 32, 37, 128, 515}) {
    const auto gx = uniform(4 * n, -5, 5, s), b = uniform(4 * n, -1, 1, s), gh = uniform(4 * n, -5, 5, s);
    auto h = uniform(n, -1, 1, s), c = uniform(n, -3, 3, s), act = std::vector<float>(4 * n);
    policy::detail::gru_gates(n, gx.data(), b.data(), gh.data(), act.data(), h.data());
    policy::detail::lstm_gates(n, gx.data(), act.data(), c.data(), h.data());
    mix(h), mix(c);
    policy::detail::bias_tanh(n, b.data(), h.data());
    mix(h);
    for (const std::size_t cols : {1, 5, 33, 128, 300}) {
      const auto a = uniform(3 * n * cols, -1, 1, s), x = uniform(cols, -2, 2, s);
      auto y = uniform(3 * n, -1, 1, s);
      policy::detail::ordered_gemv(3 * n, cols, a.data(), x.data(), y.data(), Gemv::kAccumulate);
      mix(y);
      policy::detail::ordered_gemv(3 * n, cols, a.data(), x.data(), y.data(), Gemv::kAssign);
      mix(y);
    }
  }
  for (const std::size_t rows : {2, 5}) {  // readouts: the scalar rows, blocked from 128 columns
    for (const std::size_t cols : {33, 129, 513}) {
      const auto a = uniform(rows * cols, -1, 1, s), x = uniform(cols, -2, 2, s);
      auto y = std::vector<float>(rows);
      policy::detail::ordered_gemv(rows, cols, a.data(), x.data(), y.data(), Gemv::kAssign);
      mix(y);
      policy::detail::lane_dot_rows(rows, cols, a.data(), x.data(), y.data());
      mix(y);
    }
  }
  std::printf("%016llx\n", static_cast<unsigned long long>(digest));
  return 0;
}
