// Prints a 64-bit digest of 20000 ESN steps (state and output bits) for a fixed θ and input
// sequence. Built twice by tests/policy/tests.cmake, with and without the AVX2 kernel clones,
// so CTest can check that the ISA the loader picks never changes a bit (dense and sparse kernels,
// and the Arnoldi product of a large dense W_h, through θ_0 of a 1000-unit reservoir).
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include "spsarl/policy/esn.hpp"
#include "spsarl/rng/keyed.hpp"

int main() {
  using namespace spsarl;
  std::uint64_t digest = 0xcbf29ce484222325ull;
  auto mix = [&](double v) {
    std::uint64_t b;
    std::memcpy(&b, &v, sizeof b);
    digest = (digest ^ b) * 0x100000001b3ull;
  };
  // 40 and 13 units dense; 300 units with 6 non-zeros per row on the sparse kernel (and the
  // iterative spectral radius).
  for (int n_h : {40, 13, 300}) {
    const bool sparse = n_h == 300;
    const policy::EsnConfig cfg{.n_inputs = 4, .n_outputs = 3, .reservoir_size = n_h,
                                .input_connectivity = 0.7, .reservoir_connectivity = sparse ? 0.02 : 0.7,
                                .spectral_radius = 1.0, .leaking_rate = 0.3, .output_scaling = 1.0,
                                .kernel = sparse ? policy::EsnKernel::kSparse : policy::EsnKernel::kDense};
    const Eigen::VectorXd theta = policy::initial_theta(cfg, 42);
    policy::Esn esn(cfg);
    esn.set_theta({theta.data(), static_cast<std::size_t>(theta.size())});
    esn.reset();
    rng::Stream in(rng::Key{.run_seed = 7});
    std::vector<double> s(4);
    for (int t = 0; t < 10000; ++t) {
      for (double& x : s) x = in.uniform(-2.0, 2.0);
      for (double y : esn.step(s)) mix(y);
      for (double h : esn.state()) mix(h);
    }
  }
  // policy::kOwnDenseProductMinSize units, 70 % dense: the spectral radius comes from the
  // cloned dense_product; all of θ_0 depends on it through the rescaled W_h.
  const policy::EsnConfig large{.n_inputs = 4, .n_outputs = 3, .reservoir_size = static_cast<int>(policy::kOwnDenseProductMinSize),
                                .input_connectivity = 0.7, .reservoir_connectivity = 0.7, .spectral_radius = 1.0};
  for (const double v : policy::initial_theta(large, 42)) mix(v);
  std::printf("%016llx\n", static_cast<unsigned long long>(digest));
  return 0;
}
