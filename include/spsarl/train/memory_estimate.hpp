// How much memory one process of an SPSA run needs, estimated from the config before anything
// large is allocated, and the refusal when it cannot fit.
#pragma once

#include <cstddef>
#include <string>

#include "spsarl/config/config.hpp"

namespace spsarl::train {

/// Bytes by purpose; every figure is for one process (one MPI rank).
struct MemoryEstimate {
  std::size_t theta_vectors = 0;   ///< the trainer's θ, and per runner θ_0 and the θ± scratch
  std::size_t theta_best = 0;      ///< the root's θ_best, allocated when the run starts
  std::size_t esn = 0;             ///< the float ESN of each runner (policy::esn_memory_bytes)
  std::size_t spsa = 0;            ///< SPSA's sparsity pattern (one byte per entry, per runner)
  std::size_t init_transient = 0;  ///< the double W_h and eigensolver workspace while θ_0 is built
  std::size_t checkpoint = 0;      ///< the text archive of θ while a checkpoint is written
  std::size_t per_item = 0;        ///< an iteration's work items, their outcomes and F± (grow with spsa.directions)
  std::size_t baseline = 0;        ///< code, libraries and small buffers of any run
  [[nodiscard]] std::size_t total() const noexcept {
    return theta_vectors + theta_best + esn + spsa + init_transient + checkpoint + per_item + baseline;
  }
  /// What `ranks` processes of the run on one host need together: one root (θ_best, the
  /// checkpoint buffer) and ranks − 1 workers without them.
  [[nodiscard]] std::size_t host_total(int ranks) const noexcept {
    const std::size_t worker = total() - theta_best - checkpoint;
    return total() + static_cast<std::size_t>(ranks > 1 ? ranks - 1 : 0) * worker;
  }
  /// "2.1 GiB (θ vectors 1.0 GiB, ESN 0.2 GiB, ...)".
  [[nodiscard]] std::string describe() const;
};

/// The estimate for an SPSA run of `config` (two episode runners: the trainer's and the
/// evaluator's, as `spsarl train` builds them). Calibrated against peak RSS by
/// experiments/benchmarks/scale.sh (docs/performance.md, "Scale").
[[nodiscard]] MemoryEstimate estimate_memory(const config::Config& config);

/// MemAvailable of /proc/meminfo, lowered to the cgroup's memory.max when that is set; 0 when
/// neither can be read (then nothing is refused).
[[nodiscard]] std::size_t available_memory_bytes();

/// How many ranks of this job share this host, from the launcher's environment (OpenMPI's
/// OMPI_COMM_WORLD_LOCAL_SIZE, MPICH's MPI_LOCALNRANKS); 1 outside MPI or
/// when none is set. Every rank checks the same MemAvailable at start-up, before any of them has
/// allocated, so the check must count them all.
[[nodiscard]] int ranks_on_this_host() noexcept;

/// Throws std::runtime_error naming the sizes and the keys to change when what
/// `ranks_on_host` processes of the run need together (MemoryEstimate::host_total) exceeds
/// `available` (0 = unknown: no check).
void check_memory_fits(const config::Config& config, std::size_t available, int ranks_on_host = 1);

}  // namespace spsarl::train
