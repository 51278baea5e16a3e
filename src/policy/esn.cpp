// The ESN: θ layout, initialisation (experiments/METHOD.md#esn-initialisation), kernel of (3)-(4).
#include "spsarl/policy/esn.hpp"

#include "kernel_clones.hpp"
#include "spsarl/rng/keyed.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>
#include <Spectra/GenEigsSolver.h>
#include <Spectra/MatOp/DenseGenMatProd.h>
#include <Spectra/MatOp/SparseGenMatProd.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

namespace spsarl::policy {
namespace {

// Rows of the float matrices are padded to this many entries so that every coefficient-wise
// loop runs in whole packets (SSE: 4 floats; AVX: 8) and tanh never takes Eigen's scalar tail.
constexpr Eigen::Index kPad = 8;

Eigen::Index round_up(Eigen::Index n, Eigen::Index m) { return (n + m - 1) / m * m; }

// Block indices: the `direction` coordinate of each block's kInit stream.
constexpr std::uint64_t kBlockWs = 0;
constexpr std::uint64_t kBlockWh = 1;
constexpr std::uint64_t kBlockWa = 2;

rng::Stream init_stream(std::uint64_t run_seed, std::uint64_t block) {
  return rng::Stream(rng::Key{.run_seed = run_seed, .purpose = rng::Purpose::kInit, .direction = block});
}

// Fills a sparse (rows × cols) matrix: per row `nnz` columns chosen by a partial Fisher-Yates
// shuffle, entries U[-0.5, 0.5). Column choice and value draws alternate row by row, so the
// result depends only on the stream.
//
// Rows are drawn in order but m is column-major: a row's entries lie a column apart (40 kB at
// n = 5000), and writing them one at a time cost a cache and TLB miss each, 20 of the 46 s of
// a 70 %-dense n = 5000 initialisation. A block of rows is drawn into a row-major buffer and
// copied column by column instead; the values are the same.
void fill_sparse(Eigen::Ref<Eigen::MatrixXd> m, int nnz, rng::Stream& stream) {
  constexpr Eigen::Index kRowBlock = 64;
  const auto cols = static_cast<std::uint64_t>(m.cols());
  std::vector<Eigen::Index> idx(static_cast<std::size_t>(cols));
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> block(std::min(kRowBlock, m.rows()),
                                                                                m.cols());
  for (Eigen::Index r0 = 0; r0 < m.rows(); r0 += kRowBlock) {
    const Eigen::Index rows = std::min(kRowBlock, m.rows() - r0);
    block.setZero();
    for (Eigen::Index r = 0; r < rows; ++r) {
      std::iota(idx.begin(), idx.end(), Eigen::Index{0});
      for (std::uint64_t t = 0; t < static_cast<std::uint64_t>(nnz); ++t) {
        const std::uint64_t pick = t + stream.below(cols - t);
        std::swap(idx[t], idx[pick]);
      }
      for (std::size_t t = 0; t < static_cast<std::size_t>(nnz); ++t) block(r, idx[t]) = stream.uniform(-0.5, 0.5);
    }
    m.middleRows(r0, rows) = block.topRows(rows);
  }
}

// The step kernels. Plain loops over padded float rows with a fixed summation order: GCC
// vectorises the inner loops (4 floats per SSE register), and __restrict spares it the alias
// checks. Dynamic-size Eigen expressions on these short vectors cost more in loop set-up than
// in arithmetic (measured: policy_bench, alternative C).
//
// The two product kernels are compiled for AVX2 and the baseline ISA (kernel_clones.hpp).

SPSARL_KERNEL_CLONES
void input_pre(const float* __restrict w_s, std::span<const double> input, std::size_t n_hp,
               float* __restrict pre) {
  const auto s0 = static_cast<float>(input[0]);
  for (std::size_t i = 0; i < n_hp; ++i) pre[i] = w_s[i] * s0;
  for (std::size_t j = 1; j < input.size(); ++j) {
    const float sj = static_cast<float>(input[j]);
    const float* __restrict col = w_s + j * n_hp;
    for (std::size_t i = 0; i < n_hp; ++i) pre[i] = pre[i] + col[i] * sj;
  }
}

// Four columns per pass keep `pre` in registers for four products.
SPSARL_KERNEL_CLONES
void recurrent_pre(const float* __restrict w_h, const float* __restrict h, std::size_t n_hp,
                   std::size_t n_cols, float* __restrict pre) {
  for (std::size_t j = 0; j < n_cols; j += 4) {
    const float* __restrict c0 = w_h + j * n_hp;
    const float* __restrict c1 = c0 + n_hp;
    const float* __restrict c2 = c1 + n_hp;
    const float* __restrict c3 = c2 + n_hp;
    const float h0 = h[j], h1 = h[j + 1], h2 = h[j + 2], h3 = h[j + 3];
    for (std::size_t i = 0; i < n_hp; ++i) pre[i] = pre[i] + c0[i] * h0 + c1[i] * h1 + c2[i] * h2 + c3[i] * h3;
  }
}

// W_a is stored row-major (one padded row per output), so each output is a dot product; eight
// partial sums (two SSE registers) are added in a fixed order at the end.
void readout(const float* __restrict w_a, const float* __restrict h, std::size_t n_out,
             std::size_t n_hp, float* __restrict y) {
  for (std::size_t o = 0; o < n_out; ++o) {
    const float* __restrict row = w_a + o * n_hp;
    float acc[kPad] = {};
    for (std::size_t j = 0; j < n_hp; j += kPad) {
      for (std::size_t k = 0; k < kPad; ++k) acc[k] = acc[k] + row[j + k] * h[j + k];
    }
    y[o] = ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
  }
}

// pre += W_h h over W_h's non-zeros by column: row i receives its terms in increasing column
// order, as in recurrent_pre, so both kernels give the same sums. A scatter: no vector width
// can reorder it, hence no clones.
void recurrent_pre_sparse(const std::int32_t* __restrict col_start, const std::int32_t* __restrict row,
                          const float* __restrict val, const float* __restrict h, std::size_t n_cols,
                          float* __restrict pre) {
  for (std::size_t j = 0; j < n_cols; ++j) {
    const float hj = h[j];
    for (std::int32_t q = col_start[j]; q < col_start[j + 1]; ++q) pre[row[q]] = pre[row[q]] + val[q] * hj;
  }
}

// y = A x for the Arnoldi iteration on a large dense W_h (column-major, leading dimension
// `lda`). Each y[i] is one chain of multiplies and adds in column order, so, as for the step
// kernels, the AVX2 and baseline clones give the same bits. 2.6 times faster than Eigen's
// product here (n = 5000, which Eigen runs two doubles at a time), and the products are
// nearly all of a dense initialisation's time.
SPSARL_KERNEL_CLONES
void dense_product(const double* __restrict a, std::size_t n, std::size_t lda, const double* __restrict x,
                   double* __restrict y) {
  for (std::size_t i = 0; i < n; ++i) y[i] = 0.0;
  std::size_t j = 0;
  for (; j + 4 <= n; j += 4) {
    const double* __restrict c0 = a + j * lda;
    const double* __restrict c1 = c0 + lda;
    const double* __restrict c2 = c1 + lda;
    const double* __restrict c3 = c2 + lda;
    const double x0 = x[j], x1 = x[j + 1], x2 = x[j + 2], x3 = x[j + 3];
    for (std::size_t i = 0; i < n; ++i) y[i] = y[i] + c0[i] * x0 + c1[i] * x1 + c2[i] * x2 + c3[i] * x3;
  }
  for (; j < n; ++j) {
    const double* __restrict c = a + j * lda;
    const double xj = x[j];
    for (std::size_t i = 0; i < n; ++i) y[i] = y[i] + c[i] * xj;
  }
}

// Spectra's matrix operation for dense_product.
class DenseColumnProduct {
 public:
  using Scalar = double;
  explicit DenseColumnProduct(Eigen::Ref<const Eigen::MatrixXd> m) : m_(m) {}
  [[nodiscard]] Eigen::Index rows() const { return m_.rows(); }
  [[nodiscard]] Eigen::Index cols() const { return m_.cols(); }
  void perform_op(const double* x, double* y) const {
    dense_product(m_.data(), static_cast<std::size_t>(m_.rows()), static_cast<std::size_t>(m_.outerStride()), x, y);
  }

 private:
  Eigen::Ref<const Eigen::MatrixXd> m_;
};

// Arnoldi on `op` for the few eigenvalues of largest magnitude. Several are requested because
// a random reservoir's spectrum fills a disc: the outermost eigenvalues are close in modulus,
// and asking for one alone converges slowly to whichever of them Arnoldi meets first.
//
// Measured on random reservoirs (n = 1000 and 3000, densities 0.002 to 0.7, against the full
// decomposition; n = 5000 dense) : one eigenvalue alone converged to the wrong one of two
// close moduli (-1%); 4 or more matched to 1e-9 or better. kNcv = 120 took the fewest
// products at n = 5000 on one seed (929, against 1460 for 8 in 80 and 911 for 20 in 200), but
// on another 1157 against 597 in a 300-vector subspace. At n = 1000 and 2000 the larger
// subspace did not pay (301 against 237 products, 495 against 467: a restart costs n ncv^2).
// Dense reservoirs from kLargeSubspaceMinSize units, where each product reads 72 MB or more,
// therefore use 300; smaller and sparse ones keep 120.
constexpr int kNcv = 120;
constexpr int kLargeDenseNcv = 300;
constexpr Eigen::Index kLargeSubspaceMinSize = 3000;

template <class Op>
double largest_magnitude(Op& op, Eigen::Index n, int ncv_wanted = kNcv) {
  constexpr int kNev = 4;        // eigenvalues requested
  constexpr int kMaxRestarts = 1000;
  const int nev = static_cast<int>(std::min<Eigen::Index>(kNev, n - 2));
  const int ncv = static_cast<int>(std::min<Eigen::Index>(std::max(ncv_wanted, 2 * nev + 1), n));
  Spectra::GenEigsSolver<Op> eigs(op, nev, ncv);
  eigs.init();  // Spectra's fixed-seed starting vector: every rank starts from the same bits
  eigs.compute(Spectra::SortRule::LargestMagn, kMaxRestarts, kIterativeEigenTolerance);
  if (eigs.info() != Spectra::CompInfo::Successful)
    throw std::runtime_error("spectral_radius: the Arnoldi iteration did not converge (n = " +
                             std::to_string(n) + ")");
  return eigs.eigenvalues().cwiseAbs().maxCoeff();
}

}  // namespace

EsnKernel parse_esn_kernel(std::string_view name) { return core::parse_enum<EsnKernel>(name, "ESN kernel"); }

std::string_view to_string(EsnKernel k) noexcept { return core::enum_name(k); }

bool sparse_kernel_pays(int reservoir_size, double reservoir_connectivity) noexcept {
  if (reservoir_size < kSparseKernelMinSize || reservoir_size <= 0) return false;
  const double density = static_cast<double>(nonzeros_per_row(reservoir_connectivity, reservoir_size)) /
                         static_cast<double>(reservoir_size);
  return density <= (reservoir_size >= kSparseKernelLargeSize ? kSparseKernelMaxDensityLarge : kSparseKernelMaxDensity);
}

namespace {
bool sparse_enabled_for(const EsnConfig& c) {
  if (c.kernel == EsnKernel::kSparse) return true;
  return c.kernel == EsnKernel::kAuto && sparse_kernel_pays(c.reservoir_size, c.reservoir_connectivity);
}
}  // namespace

std::size_t esn_memory_bytes(const EsnConfig& c) {
  check_esn_config(c);
  const auto n_hp = static_cast<std::size_t>(round_up(c.reservoir_size, kPad));
  const auto n_h = static_cast<std::size_t>(c.reservoir_size);
  std::size_t bytes = sizeof(float) * n_hp * (static_cast<std::size_t>(c.n_inputs + c.n_outputs) + 3);
  bytes += sizeof(double) * (n_h + static_cast<std::size_t>(c.n_outputs));
  if (sparse_enabled_for(c)) {
    const std::size_t nnz = n_h * static_cast<std::size_t>(nonzeros_per_row(c.reservoir_connectivity, c.reservoir_size));
    bytes += (sizeof(float) + sizeof(std::int32_t)) * nnz + sizeof(std::int32_t) * (n_h + 1);
  } else {
    bytes += sizeof(float) * n_hp * n_hp;
  }
  return bytes;
}

void check_esn_config(const EsnConfig& c) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("EsnConfig: " + what); };
  if (c.n_inputs <= 0) fail("n_inputs must be > 0, got " + std::to_string(c.n_inputs));
  if (c.n_outputs <= 0) fail("n_outputs must be > 0, got " + std::to_string(c.n_outputs));
  if (c.reservoir_size <= 0) fail("reservoir_size must be > 0, got " + std::to_string(c.reservoir_size));
  if (!(c.input_connectivity > 0.0 && c.input_connectivity <= 1.0))
    fail("input_connectivity must be in (0, 1], got " + std::to_string(c.input_connectivity));
  if (!(c.reservoir_connectivity > 0.0 && c.reservoir_connectivity <= 1.0))
    fail("reservoir_connectivity must be in (0, 1], got " + std::to_string(c.reservoir_connectivity));
  if (!(c.leaking_rate > 0.0 && c.leaking_rate <= 1.0))
    fail("leaking_rate must be in (0, 1], got " + std::to_string(c.leaking_rate));
  if (!(std::isfinite(c.spectral_radius) && c.spectral_radius >= 0.0))
    fail("spectral_radius must be finite and >= 0, got " + std::to_string(c.spectral_radius));
  if (!(std::isfinite(c.output_scaling) && c.output_scaling >= 0.0))
    fail("output_scaling must be finite and >= 0, got " + std::to_string(c.output_scaling));
}

optim::BlockLayout esn_layout(const EsnConfig& c) {
  check_esn_config(c);
  const Eigen::Index n_in = c.n_inputs, n_h = c.reservoir_size, n_out = c.n_outputs;
  optim::BlockLayout layout;
  layout.push_back({.name = "W_s", .offset = 0, .rows = n_h, .cols = n_in});
  layout.push_back({.name = "W_h", .offset = n_h * n_in, .rows = n_h, .cols = n_h});
  layout.push_back({.name = "W_a", .offset = n_h * n_in + n_h * n_h, .rows = n_out, .cols = n_h});
  return layout;
}

int nonzeros_per_row(double connectivity, int row_length) {
  if (row_length <= 0) throw std::invalid_argument("nonzeros_per_row: row_length must be > 0");
  if (!(connectivity > 0.0 && connectivity <= 1.0))
    throw std::invalid_argument("nonzeros_per_row: connectivity must be in (0, 1]");
  const double k = std::ceil(connectivity * row_length - 1e-9);
  return std::clamp(static_cast<int>(k), 1, row_length);
}

double spectral_radius(Eigen::Ref<const Eigen::MatrixXd> m) {
  if (m.rows() != m.cols() || m.rows() == 0)
    throw std::invalid_argument("spectral_radius: matrix must be square and non-empty");
  return m.rows() <= kDenseEigenMaxSize ? spectral_radius_dense(m) : spectral_radius_iterative(m);
}

double spectral_radius_iterative(Eigen::Ref<const Eigen::MatrixXd> m) {
  if (m.rows() != m.cols() || m.rows() < 3)
    throw std::invalid_argument("spectral_radius_iterative: matrix must be square with n >= 3");
  const Eigen::Index nnz = (m.array() != 0.0).count();
  // CSR costs 12 bytes a non-zero against 8 per dense entry: sparse pays below 2/3 density.
  if (3 * nnz < 2 * m.size()) {
    const Eigen::SparseMatrix<double> sparse = m.sparseView();
    Spectra::SparseGenMatProd<double> op(sparse);
    return largest_magnitude(op, m.rows());
  }
  // Below kOwnDenseProductMinSize Eigen's product is kept: its summation order differs from
  // dense_product's, and every config below that size keeps the bits it had.
  if (m.rows() >= kOwnDenseProductMinSize) {
    DenseColumnProduct op(m);
    return largest_magnitude(op, m.rows(), m.rows() >= kLargeSubspaceMinSize ? kLargeDenseNcv : kNcv);
  }
  Spectra::DenseGenMatProd<double> op(m);
  return largest_magnitude(op, m.rows());
}

double spectral_radius_dense(Eigen::Ref<const Eigen::MatrixXd> m) {
  if (m.rows() != m.cols() || m.rows() == 0)
    throw std::invalid_argument("spectral_radius: matrix must be square and non-empty");
  Eigen::EigenSolver<Eigen::MatrixXd> solver(m, /*computeEigenvectors=*/false);
  if (solver.info() != Eigen::Success)
    throw std::runtime_error("spectral_radius: the eigenvalue iteration did not converge");
  return solver.eigenvalues().cwiseAbs().maxCoeff();
}

namespace {

// Rescales m from its spectral radius rho to target (>= 0).
void rescale(Eigen::Ref<Eigen::MatrixXd> m, double target, double rho) {
  // A zero or nilpotent W_h has no eigenvalue to rescale; the relative threshold keeps a matrix
  // of round-off-sized eigenvalues from being blown up into noise.
  const double norm = m.norm();
  if (!std::isfinite(rho) || !(rho > 1e-10 * std::max(norm, 1e-300))) {
    throw std::runtime_error("scale_to_spectral_radius: W_h is zero or nilpotent (largest |eigenvalue| " +
                             std::to_string(rho) + ", Frobenius norm " + std::to_string(norm) +
                             "); raise reservoir_connectivity or use another seed");
  }
  m *= target / rho;
}

}  // namespace

void scale_to_spectral_radius(Eigen::Ref<Eigen::MatrixXd> m, double target) {
  if (!(std::isfinite(target) && target >= 0.0))
    throw std::invalid_argument("scale_to_spectral_radius: target must be finite and >= 0");
  rescale(m, target, spectral_radius(m));
}

void initial_reservoir(Eigen::Ref<Eigen::MatrixXd> w_s, Eigen::Ref<Eigen::MatrixXd> w_h, const EsnConfig& c,
                       std::uint64_t run_seed, std::uint64_t block_s, std::uint64_t block_h) {
  check_esn_config(c);
  rng::Stream s_stream = init_stream(run_seed, block_s);
  fill_sparse(w_s, nonzeros_per_row(c.input_connectivity, static_cast<int>(w_s.cols())), s_stream);
  rng::Stream h_stream = init_stream(run_seed, block_h);
  fill_sparse(w_h, nonzeros_per_row(c.reservoir_connectivity, c.reservoir_size), h_stream);
  if (c.spectral_radius == 0.0) {
    w_h.setZero();
  } else {
    rescale(w_h, c.spectral_radius, spectral_radius(w_h));
  }
}

Eigen::VectorXd initial_theta(const EsnConfig& c, std::uint64_t run_seed) {
  const optim::BlockLayout layout = esn_layout(c);  // validates c
  const Eigen::Index n_in = c.n_inputs, n_h = c.reservoir_size, n_out = c.n_outputs;
  Eigen::VectorXd theta(optim::layout_size(layout));
  // The blocks are filled in place, column-major as the layout promises: no second copy of
  // W_h (200 MB at n = 5000).
  using Block = Eigen::Map<Eigen::MatrixXd>;
  Block w_s(theta.data() + layout[0].offset, n_h, n_in);
  Block w_h(theta.data() + layout[1].offset, n_h, n_h);
  initial_reservoir(w_s, w_h, c, run_seed, kBlockWs, kBlockWh);
  Block w_a(theta.data() + layout[2].offset, n_out, n_h);
  rng::Stream a_stream = init_stream(run_seed, kBlockWa);
  for (Eigen::Index j = 0; j < n_h; ++j)
    for (Eigen::Index i = 0; i < n_out; ++i) w_a(i, j) = a_stream.uniform(-0.5, 0.5) * c.output_scaling;
  return theta;
}

Esn::Esn(const EsnConfig& config)
    : config_(config),
      n_in_(0),
      n_h_(0),
      n_out_(0),
      n_hp_(0),
      n_op_(0),
      theta_size_(0),
      leak_(0.0f),
      keep_(0.0f) {
  theta_size_ = optim::layout_size(esn_layout(config));  // validates config
  n_in_ = static_cast<std::size_t>(config.n_inputs);
  n_h_ = static_cast<std::size_t>(config.reservoir_size);
  n_out_ = static_cast<std::size_t>(config.n_outputs);
  n_hp_ = round_up(config.reservoir_size, kPad);
  n_op_ = config.n_outputs;
  leak_ = static_cast<float>(config.leaking_rate);
  keep_ = static_cast<float>(1.0 - config.leaking_rate);
  w_s_ = Eigen::MatrixXf::Zero(n_hp_, config.n_inputs);
  sparse_enabled_ = sparse_enabled_for(config);
  if (sparse_enabled_) {
    // Room for the initial pattern's non-zeros: with keep_sparsity (or a W_h that is never
    // perturbed) every θ of the run fits.
    const std::size_t nnz =
        n_h_ * static_cast<std::size_t>(nonzeros_per_row(config.reservoir_connectivity, config.reservoir_size));
    col_start_.assign(n_h_ + 1, 0);
    row_.assign(nnz, 0);
    val_.assign(nnz, 0.0f);
  } else {
    w_h_ = Eigen::MatrixXf::Zero(n_hp_, n_hp_);
    dense_ready_ = true;
  }
  w_a_ = RowMatrixXf::Zero(n_op_, n_hp_);
  h_ = Eigen::ArrayXf::Zero(n_hp_);
  pre_ = Eigen::ArrayXf::Zero(n_hp_);
  y_ = Eigen::ArrayXf::Zero(n_op_);
  h_out_ = Eigen::VectorXd::Zero(config.reservoir_size);
  y_out_ = Eigen::VectorXd::Zero(config.n_outputs);
}

void Esn::set_theta(std::span<const double> theta) {
  if (static_cast<Eigen::Index>(theta.size()) != theta_size_) {
    throw std::invalid_argument("Esn::set_theta: theta has " + std::to_string(theta.size()) +
                                " entries, the layout needs " + std::to_string(theta_size_));
  }
  const auto n_in = static_cast<Eigen::Index>(n_in_), n_h = static_cast<Eigen::Index>(n_h_),
             n_out = static_cast<Eigen::Index>(n_out_);
  using ConstMap = Eigen::Map<const Eigen::MatrixXd>;
  const ConstMap w_s(theta.data(), n_h, n_in);
  const ConstMap w_a(theta.data() + n_h * n_in + n_h * n_h, n_out, n_h);
  // The padding rows and columns stay zero from the constructor.
  w_s_.topRows(n_h) = w_s.cast<float>();
  const std::span<const double> w_h = theta.subspan(static_cast<std::size_t>(n_h * n_in), n_h_ * n_h_);
  use_sparse_ = sparse_enabled_ && load_sparse_w_h(w_h);
  if (!use_sparse_) load_dense_w_h(w_h);
  w_a_.topLeftCorner(n_out, n_h) = w_a.cast<float>();
}

// Fills the CSC arrays from the column-major W_h block; false (arrays unusable) when W_h has
// more non-zeros than the initial pattern, e.g. a θ perturbed without keep_sparsity.
bool Esn::load_sparse_w_h(std::span<const double> w_h) {
  const std::size_t cap = val_.size();
  std::size_t q = 0;
  for (std::size_t j = 0; j < n_h_; ++j) {
    col_start_[j] = static_cast<std::int32_t>(q);
    const double* col = w_h.data() + j * n_h_;
    for (std::size_t i = 0; i < n_h_; ++i) {
      const auto v = static_cast<float>(col[i]);
      if (v == 0.0f) continue;  // the float the dense kernel would multiply by
      if (q == cap) return false;
      row_[q] = static_cast<std::int32_t>(i);
      val_[q++] = v;
    }
  }
  col_start_[n_h_] = static_cast<std::int32_t>(q);
  return true;
}

void Esn::load_dense_w_h(std::span<const double> w_h) {
  const auto n_h = static_cast<Eigen::Index>(n_h_);
  // Allocated here only for a sparse-kernel ESN whose θ outgrew the pattern: once per run.
  if (!dense_ready_) {
    w_h_ = Eigen::MatrixXf::Zero(n_hp_, n_hp_);
    dense_ready_ = true;
  }
  w_h_.topLeftCorner(n_h, n_h) = Eigen::Map<const Eigen::MatrixXd>(w_h.data(), n_h, n_h).cast<float>();
}

void Esn::reset() noexcept {
  h_.setZero();
  h_out_.setZero();
  y_out_.setZero();
}

void Esn::set_state(std::span<const double> h) {
  if (h.size() != n_h_) {
    throw std::invalid_argument("Esn::set_state: state has " + std::to_string(h.size()) +
                                " entries, the reservoir has " + std::to_string(n_h_));
  }
  const auto n_h = static_cast<Eigen::Index>(n_h_);
  const Eigen::Map<const Eigen::ArrayXd> src(h.data(), n_h);
  h_.head(n_h) = src.cast<float>();
  h_out_ = h_.head(n_h).cast<double>().matrix();
}

std::span<const double> Esn::step(std::span<const double> input) {
  if (input.size() != n_in_) {
    throw std::invalid_argument("Esn::step: input has " + std::to_string(input.size()) +
                                " entries, the ESN expects " + std::to_string(n_in_));
  }
  const auto n_hp = static_cast<std::size_t>(n_hp_);
  const std::size_t n_hcols = static_cast<std::size_t>(round_up(static_cast<Eigen::Index>(n_h_), 4));
  // pre = W_s s_t + W_h h_{t-1} (eq. (3)).
  input_pre(w_s_.data(), input, n_hp, pre_.data());
  if (use_sparse_) {
    recurrent_pre_sparse(col_start_.data(), row_.data(), val_.data(), h_.data(), n_h_, pre_.data());
  } else {
    recurrent_pre(w_h_.data(), h_.data(), n_hp, n_hcols, pre_.data());
  }
  // Eq. (3): the leaky update; tanh is Eigen's vectorised float approximation (one fused loop).
  h_ = keep_ * h_ + leak_ * pre_.tanh();
  // Eq. (4): y = W_a h.
  readout(w_a_.data(), h_.data(), n_out_, n_hp, y_.data());
  const auto n_h = static_cast<Eigen::Index>(n_h_), n_out = static_cast<Eigen::Index>(n_out_);
  h_out_ = h_.head(n_h).cast<double>().matrix();
  y_out_ = y_.head(n_out).cast<double>().matrix();
  return {y_out_.data(), n_out_};
}

}  // namespace spsarl::policy
