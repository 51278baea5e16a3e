// The per-process memory estimate of an SPSA run and the up-front refusal.
#include "spsarl/train/memory_estimate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <string>

#include "spsarl/env/registry.hpp"
#include "spsarl/policy/esn.hpp"
#include "spsarl/train/task_setup.hpp"
#include "spsarl/train/work_item.hpp"

namespace spsarl::train {
namespace {

// A checkpoint holds a copy of θ (Algorithm::state()); the file is streamed from it (format 2
// of include/spsarl/checkpoint/checkpoint.hpp), with no further copy.
constexpr std::size_t kCheckpointBytesPerEntry = sizeof(double);
constexpr std::size_t kRunners = 2;          // the trainer's and the evaluator's
constexpr std::size_t kKrylovVectors = 300;  // Spectra's largest subspace (policy/esn.cpp)
// Code, libraries (HDF5, MPI, Boost) and small buffers: peak RSS of a 40-unit run is ~18 MB
// serial (scale.sh), more under MPI.
constexpr std::size_t kProcessBaseline = 48u << 20;

// Per work item of one iteration: the item (the trainer's batch, on every rank), its outcome, and
// under MPI the exchange of outcomes (the static gather's own and gathered copies, or the dynamic
// schedule's two words an item): 2 × 16 bytes. Per direction: F⁺ and F⁻.
constexpr std::size_t kBytesPerItem = sizeof(WorkItem) + sizeof(EpisodeOutcome) + 2 * 16;
constexpr std::size_t kBytesPerDirection = 2 * sizeof(double);

double gib(std::size_t b) { return static_cast<double>(b) / (1024.0 * 1024.0 * 1024.0); }

}  // namespace

std::string MemoryEstimate::describe() const {
  return fmt::format(
      "{:.2f} GiB (θ vectors {:.2f}, θ_best {:.2f}, policy {:.2f}, SPSA pattern {:.2f}, "
      "initialisation {:.2f}, checkpoint {:.2f}, work items {:.2f}, process {:.2f})",
      gib(total()), gib(theta_vectors), gib(theta_best), gib(esn), gib(spsa), gib(init_transient), gib(checkpoint),
      gib(per_item), gib(baseline));
}

MemoryEstimate estimate_memory(const config::Config& c) {
  const auto environment = env::make(c.env.id, c.env.options());
  const policy::PolicyConfig policy = policy_config(c, *environment);
  const policy::EsnConfig& esn = policy.esn;
  const auto d = static_cast<std::size_t>(optim::layout_size(policy::policy_layout(policy)));
  // The eigensolver's transient belongs to ESN reservoirs only.
  const auto n = static_cast<std::size_t>(policy.type == policy::PolicyType::kEsn ? esn.reservoir_size : 0);
  MemoryEstimate m;
  m.theta_vectors = sizeof(double) * d * (1 + 2 * kRunners);
  // One more θ on the root (run/observers.hpp, BestThetaTracker); a checkpoint borrows it, no copy.
  m.theta_best = sizeof(double) * d;
  m.esn = kRunners * policy::policy_memory_bytes(policy);
  m.spsa = kRunners * d;
  // initial_theta fills W_h inside θ (plus a 64-row block); the iterative eigensolver adds its Krylov basis
  // and, for a sparse W_h, a compressed copy (12 bytes a non-zero).
  const std::size_t nnz =
      n == 0 ? 0
             : n * static_cast<std::size_t>(policy::nonzeros_per_row(esn.reservoir_connectivity, esn.reservoir_size));
  m.init_transient = sizeof(double) * (d + (64 + kKrylovVectors) * n) + (3 * nnz < 2 * n * n ? 12 * nnz : 0);
  m.checkpoint = kCheckpointBytesPerEntry * d;
  // An iteration's batch: the evaluation episodes of θ_k, then a (+, −) pair per direction and
  // episode (train/work_item.cpp), all held at once.
  const auto dirs = static_cast<std::size_t>(std::max(c.spsa.directions, 0));
  const std::size_t items = static_cast<std::size_t>(std::max(c.spsa.evaluation_episodes, 0)) +
                            2 * dirs * static_cast<std::size_t>(std::max(c.spsa.episodes_per_evaluation, 0));
  m.per_item = kBytesPerItem * items + kBytesPerDirection * dirs;
  m.baseline = kProcessBaseline;
  return m;
}

std::size_t available_memory_bytes() {
  std::size_t avail = 0;
  std::ifstream meminfo("/proc/meminfo");
  for (std::string key; meminfo >> key;) {
    std::size_t kib = 0;
    std::string unit;
    meminfo >> kib >> unit;
    if (key == "MemAvailable:") avail = kib * 1024;
  }
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  std::string limit;
  if (cgroup >> limit && limit != "max") {
    try {
      const std::size_t lim = std::stoull(limit);
      avail = avail == 0 ? lim : std::min(avail, lim);
    } catch (const std::exception&) {
    }
  }
  return avail;
}

int ranks_on_this_host() noexcept {
  // Only what the MPI library sets for this job's ranks: a batch
  // script's SLURM_NTASKS_PER_NODE also reaches a serial run inside it, which is one process.
  for (const char* name : {"OMPI_COMM_WORLD_LOCAL_SIZE", "MPI_LOCALNRANKS"}) {
    const char* v = std::getenv(name);
    if (v == nullptr) continue;
    char* end = nullptr;
    const long n = std::strtol(v, &end, 10);
    if (end != v && *end == '\0' && n >= 1 && n <= 1'000'000) return static_cast<int>(n);
  }
  return 1;
}

namespace {
// The key that sizes the config's policy, with its value.
std::string size_key(const config::Config& c) {
  switch (c.policy.type) {
    case policy::PolicyType::kEsn:
      return fmt::format("policy.reservoir_size ({})", c.policy.reservoir_size);
    case policy::PolicyType::kLinear:
      return "the observation (a linear policy has no hidden units)";
    default:
      return fmt::format("policy.hidden_size ({}) or policy.layers ({})", c.policy.hidden_size, c.policy.layers);
  }
}
}  // namespace

void check_memory_fits(const config::Config& c, std::size_t available, int ranks_on_host) {
  if (available == 0 || c.run.method != config::Method::kSpsa) return;
  const MemoryEstimate m = estimate_memory(c);
  const std::size_t need = m.host_total(ranks_on_host);
  if (need <= available) return;
  const std::string together =
      ranks_on_host > 1 ? fmt::format(", {:.2f} GiB for the {} ranks on this host,", gib(need), ranks_on_host) : "";
  throw std::runtime_error(fmt::format(
      "the run needs about {} per process{} but only {:.2f} GiB is available; lower "
      "{}{} or run fewer ranks per host",
      m.describe(), together, gib(available), size_key(c),
      m.per_item > m.total() / 2 ? fmt::format(", spsa.directions ({}) or spsa.episodes_per_evaluation ({})",
                                               c.spsa.directions, c.spsa.episodes_per_evaluation)
                                 : ""));
}

}  // namespace spsarl::train
