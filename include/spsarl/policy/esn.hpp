// The echo state network of the policy (paper eqs. (3)-(4)): its configuration, the layout of θ
// over its three weight matrices, the keyed initialisation, and the fast single-step kernel.
#pragma once

#include "spsarl/core/enum_names.hpp"
#include "spsarl/optim/blocks.hpp"
#include "spsarl/policy/core.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace spsarl::policy {

/// Which W_h h product the ESN step uses. Both give the same values (see Esn); they differ only
/// in speed, so the choice never changes a result.
enum class EsnKernel {
  kAuto,    ///< sparse when sparse_kernel_pays(n_h, connectivity), else dense
  kDense,   ///< padded dense columns (the only kernel before sparse reservoirs)
  kSparse,  ///< compressed columns of W_h's non-zeros, dense fallback for a θ that outgrows them
};

inline constexpr core::EnumNames<EsnKernel, 3> kEsnKernelNames{
    {{"auto", EsnKernel::kAuto}, {"dense", EsnKernel::kDense}, {"sparse", EsnKernel::kSparse}}};
[[nodiscard]] constexpr const auto& enum_names(EsnKernel) noexcept { return kEsnKernelNames; }

/// A name of kEsnKernelNames, exactly; std::invalid_argument listing them otherwise.
[[nodiscard]] EsnKernel parse_esn_kernel(std::string_view name);
[[nodiscard]] std::string_view to_string(EsnKernel k) noexcept;

/// Shape and initialisation hyperparameters of an ESN (Table 1 of the paper). Plain data: the
/// config layer validates it; the functions below only reject nonsense (sizes <= 0 and the like)
/// with std::invalid_argument.
struct EsnConfig {
  int n_inputs = 0;                     ///< dimension of the (filtered) observation s_t
  int n_outputs = 0;                    ///< dimension of y_t (see head_outputs)
  int reservoir_size = 40;              ///< n_h
  double input_connectivity = 0.7;      ///< fraction of non-zeros per row of W_s
  double reservoir_connectivity = 0.7;  ///< fraction of non-zeros per row of W_h
  double spectral_radius = 1.0;         ///< largest |eigenvalue| of the initial W_h
  double leaking_rate = 0.3;            ///< β of eq. (3)
  double output_scaling = 0.1;          ///< factor on the initial W_a
  EsnKernel kernel = EsnKernel::kAuto;  ///< W_h h product (speed only)
};

/// The measured rule behind EsnKernel::kAuto (experiments/benchmarks/policy_bench.cpp,
/// BM_EsnStepKernel, experiments/results/scale/kernel_crossover.txt): the sparse kernel pays
/// from kSparseKernelMinSize units when W_h keeps at most kSparseKernelMaxDensity of its
/// entries, or kSparseKernelMaxDensityLarge from kSparseKernelLargeSize units, where the dense
/// kernel streams more memory than the caches hold (crossover ~0.1 at n = 100-200, ~0.2 at
/// n = 1000, 0.3-0.5 at n = 5000).
inline constexpr double kSparseKernelMaxDensity = 0.05;
inline constexpr double kSparseKernelMaxDensityLarge = 0.2;
inline constexpr int kSparseKernelMinSize = 100;
inline constexpr int kSparseKernelLargeSize = 1000;
[[nodiscard]] bool sparse_kernel_pays(int reservoir_size, double reservoir_connectivity) noexcept;

/// Bytes an Esn of `config` holds (its float matrices, the sparse arrays when the kernel is
/// sparse, state buffers), for the up-front memory estimate.
[[nodiscard]] std::size_t esn_memory_bytes(const EsnConfig& config);

/// Throws std::invalid_argument if `config` cannot describe an ESN (sizes <= 0, connectivities
/// outside (0, 1], leaking rate outside (0, 1], a negative or non-finite radius or scaling).
void check_esn_config(const EsnConfig& config);

/// The blocks of θ: W_s (n_h × n_in), W_h (n_h × n_h), W_a (n_out × n_h), in this order, each
/// column-major (see optim/blocks.hpp).
[[nodiscard]] optim::BlockLayout esn_layout(const EsnConfig& config);

/// Number of non-zeros kept per reservoir row for a connectivity over rows of `row_length`:
/// ceil(connectivity * row_length) clamped to [1, row_length]. A 1e-9 slack keeps products such
/// as 0.7 * 40 that land a rounding error above an integer from gaining one entry.
[[nodiscard]] int nonzeros_per_row(double connectivity, int row_length);

/// Square matrices up to this size get the full dense eigendecomposition (O(n^3), exact to
/// rounding); larger ones the iterative solver. 200 keeps every config with up to 200 units
/// (all of the paper's, 40 units) bit-identical to the results made before the iterative
/// solver existed, and costs at most ~30 ms.
inline constexpr Eigen::Index kDenseEigenMaxSize = 200;

/// Largest |eigenvalue| of a square matrix: spectral_radius_dense up to kDenseEigenMaxSize,
/// spectral_radius_iterative above. Deterministic: the same binary and matrix give the same
/// bits on every rank. Throws std::runtime_error if the eigenvalue iteration does not converge.
[[nodiscard]] double spectral_radius(Eigen::Ref<const Eigen::MatrixXd> m);
/// Eigen::EigenSolver on the dense matrix (all n eigenvalues).
[[nodiscard]] double spectral_radius_dense(Eigen::Ref<const Eigen::MatrixXd> m);
/// Implicitly restarted Arnoldi (Spectra::GenEigsSolver, a fixed starting vector) for the few
/// largest-magnitude eigenvalues, on the sparse or the dense matrix, whichever stores fewer
/// bytes. Spectra's residual tolerance is kIterativeEigenTolerance; the modulus it returns
/// matched the full decomposition to 1e-9 relative or better in every measured case (tests
/// require 1e-8). O(nnz) per product, a few hundred products.
[[nodiscard]] double spectral_radius_iterative(Eigen::Ref<const Eigen::MatrixXd> m);
inline constexpr double kIterativeEigenTolerance = 1e-6;
/// From this size a dense W_h's Arnoldi products use spsarl's own fixed-order kernel (AVX2 and
/// baseline clones agree bit for bit) instead of Eigen's; smaller sizes keep Eigen's product,
/// so their radius, hence their runs, keep the bits they had before the kernel existed.
inline constexpr Eigen::Index kOwnDenseProductMinSize = 1000;

/// Rescales `m` in place so that its spectral radius equals `target` (>= 0). Throws
/// std::runtime_error if `m` is zero or numerically nilpotent (no rescaling can reach `target`).
void scale_to_spectral_radius(Eigen::Ref<Eigen::MatrixXd> m, double target);

/// θ_0 (experiments/METHOD.md#esn-initialisation): per row nonzeros_per_row(...) random entries of
/// W_s and of W_h, uniform in [-0.5, 0.5); W_h rescaled to the spectral radius; W_a uniform in
/// [-0.5, 0.5) times output_scaling. A pure function of (config, run_seed): every draw comes from
/// rng::Stream(Key{run_seed, Purpose::kInit, direction = block index}), and the non-zero columns
/// are chosen by a partial Fisher-Yates on Stream::below.
[[nodiscard]] Eigen::VectorXd initial_theta(const EsnConfig& config, std::uint64_t run_seed);

/// The reservoir part of initial_theta, for one reservoir of `config` whose input weights
/// `w_s` (n_h × inputs) and recurrent weights `w_h` (n_h × n_h) are filled in place from the
/// kInit streams of directions `block_s` and `block_h` (a deep ESN's stacked reservoirs use
/// their own block indices; W_s's connectivity applies over w_s.cols() inputs).
void initial_reservoir(Eigen::Ref<Eigen::MatrixXd> w_s, Eigen::Ref<Eigen::MatrixXd> w_h, const EsnConfig& config,
                       std::uint64_t run_seed, std::uint64_t block_s, std::uint64_t block_h);

/// One ESN (eqs. (3)-(4)): h_t = (1-β) h_{t-1} + β tanh(W_h h_{t-1} + W_s s_t), y_t = W_a h_t.
///
/// Implementation choice (measured in experiments/benchmarks/policy_bench.cpp, 40 units, portable
/// SSE2 build): the weights and the state are stored in float, rows padded to a multiple of 8
/// with zero weights; W_s s + W_h h are plain loops that GCC vectorises (4 columns per pass),
/// tanh is Eigen's vectorised float rational approximation (`.array().tanh()`, Packet4f), and
/// y = W_a h uses a row-major W_a with 8 partial sums per output. This is about 4.8x faster than
/// the naive double step (scalar std::tanh dominates that one), 2.1x faster than double storage
/// with a vectorised double rational tanh, and 1.15x faster than float with Eigen's general
/// mat-vec products (whose set-up costs show at this size).
/// Accuracy against the double reference (esn_reference.hpp, tests/policy/esn_test.cpp): the
/// state stays within 2e-7 and the output within 4e-7 (readout weights of order 1) over 5000
/// steps, since the float rounding of θ (relative 6e-8) and of tanh (absolute ~1e-7) do not
/// accumulate in a contracting leaky reservoir; the tests allow 1e-5. A greedy head can flip
/// only on outputs tied to that precision.
/// Deterministic: the same binary and input give the same bits (no threads, a fixed summation
/// order, -ffp-contract=off).
/// Sparse kernel: each row's pre-activation adds its non-zero terms in increasing column order,
/// exactly as the dense kernel adds all terms, and adding a zero term x·0 to a non-zero sum
/// leaves it unchanged; the two kernels therefore give equal values (only the sign of an exact
/// zero could differ). Checked by tests/policy (SparseKernelMatchesDense).
class Esn final : public Core {
 public:
  /// Allocates all storage; θ is zero until set_theta.
  explicit Esn(const EsnConfig& config);

  /// Whether the sparse W_h kernel is enabled (EsnKernel and sparse_kernel_pays).
  [[nodiscard]] bool sparse_enabled() const noexcept { return sparse_enabled_; }
  /// Whether the θ last loaded runs on the sparse kernel (it fits W_h's non-zero budget).
  [[nodiscard]] bool using_sparse() const noexcept { return use_sparse_; }

  [[nodiscard]] const EsnConfig& config() const noexcept { return config_; }
  /// Size of θ (= optim::layout_size(esn_layout(config()))).
  [[nodiscard]] Eigen::Index theta_size() const noexcept override { return theta_size_; }
  [[nodiscard]] int n_inputs() const noexcept override { return config_.n_inputs; }
  [[nodiscard]] int n_outputs() const noexcept override { return config_.n_outputs; }

  /// Loads θ (layout of esn_layout), rounding it to float. Throws std::invalid_argument on a
  /// wrong size. Called once per episode; does not allocate.
  void set_theta(std::span<const double> theta) override;
  /// h = 0, as at the start of every episode.
  void reset() noexcept override;
  /// Sets h (size n_h, rounded to float). Throws std::invalid_argument on a wrong size.
  void set_state(std::span<const double> h);

  /// One step of eqs. (3)-(4) with input s_t (size n_inputs, else std::invalid_argument).
  /// Returns y_t, valid until the next step; allocates nothing.
  std::span<const double> step(std::span<const double> input) override;

  /// The state h_t after the last step (size n_h).
  [[nodiscard]] std::span<const double> state() const noexcept { return {h_out_.data(), n_h_}; }
  /// The readout's input: h_t.
  [[nodiscard]] std::span<const double> features() const noexcept override { return state(); }
  /// y_t of the last step (size n_outputs).
  [[nodiscard]] std::span<const double> output() const noexcept { return {y_out_.data(), n_out_}; }

 private:
  EsnConfig config_;
  std::size_t n_in_, n_h_, n_out_;
  Eigen::Index n_hp_, n_op_;  // n_h padded to a multiple of 8; n_out
  Eigen::Index theta_size_;
  float leak_, keep_;         // β and 1 - β
  Eigen::MatrixXf w_s_;       // n_hp × n_in, padding rows zero
  Eigen::MatrixXf w_h_;       // n_hp × n_hp, padding rows and columns zero
  using RowMatrixXf = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  RowMatrixXf w_a_;           // n_out × n_hp row-major (a dot product per output), padding zero
  Eigen::ArrayXf h_;          // n_hp, padding stays zero because tanh(0) = 0
  Eigen::ArrayXf pre_;        // n_hp pre-activation
  Eigen::ArrayXf y_;          // n_out
  Eigen::VectorXd h_out_;     // h_t in double (what state() returns)
  Eigen::VectorXd y_out_;     // y_t in double (what step() returns)
  // The sparse kernel: W_h's non-zeros by column (CSC), so a step adds each row's terms in the
  // same column order as the dense kernel. Capacity: the non-zeros of the initial pattern.
  bool sparse_enabled_ = false;
  bool use_sparse_ = false;
  bool dense_ready_ = false;          // w_h_ allocated (always, unless the sparse kernel is on)
  std::vector<std::int32_t> col_start_;  // n_h + 1
  std::vector<std::int32_t> row_;        // capacity
  std::vector<float> val_;               // capacity
  void load_dense_w_h(std::span<const double> theta_w_h);
  bool load_sparse_w_h(std::span<const double> theta_w_h);
};

}  // namespace spsarl::policy
