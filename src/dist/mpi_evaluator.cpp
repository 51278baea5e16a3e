// Static round-robin split of work items over ranks, with the replica check and fault injection.
#include "spsarl/dist/mpi_evaluator.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "spsarl/rng/keyed.hpp"
#include "spsarl/train/trainer.hpp"

namespace spsarl::dist {
namespace {

// The iteration key: all that the root sends per iteration.
struct IterationKey {
  std::int64_t k;
  std::uint64_t iteration_seed;
  std::int64_t flags;  // bit 0: stop after this batch
};
static_assert(sizeof(IterationKey) == 24);

struct WireOutcome {
  double total_reward;
  std::int64_t steps;
};
static_assert(sizeof(WireOutcome) == 16);

}  // namespace

MpiEvaluator::MpiEvaluator(const config::Config& config, Communicator comm, std::function<bool()> stop_source,
                           const train::FaultPlan& faults)
    : runner_(config),
      faults_(faults),
      comm_(std::move(comm)),
      stop_source_(std::move(stop_source)),
      run_seed_(config.run.seed),
      hash_every_(config.run.hash_check_every) {}

void MpiEvaluator::evaluate(const optim::Spsa& spsa, const optim::Ask& ask, std::span<const train::WorkItem> items,
                            const Eigen::VectorXd& theta, std::span<train::EpisodeOutcome> out) {
  const int p = comm_.size(), me = comm_.rank();

  // 1. The key. Every rank could compute it; broadcasting it keeps the ranks in lockstep and
  //    carries the root's stop decision, so all ranks stop at the same iteration.
  IterationKey key{ask.k, rng::derive_seed({.run_seed = run_seed_, .purpose = rng::Purpose::kDelta, .iteration = static_cast<std::uint64_t>(ask.k)}), 0};
  if (me == 0 && stop_source_ && stop_source_()) key.flags |= 1;
  comm_.broadcast(&key, sizeof key, 0);
  if (key.k != ask.k || key.iteration_seed != rng::derive_seed({.run_seed = run_seed_, .purpose = rng::Purpose::kDelta, .iteration = static_cast<std::uint64_t>(ask.k)}))
    throw std::runtime_error(fmt::format("rank {} is at iteration {} but the root sent the key of iteration {}",
                                         me, ask.k, key.k));
  stop_ = (key.flags & 1) != 0;

  if (batches_ % hash_every_ == 0) replica_check(ask.k, theta);
  maybe_inject_fault(ask.k);

  // 2. This rank's share: item i goes to rank i mod P.
  mine_.clear();
  for (std::size_t i = static_cast<std::size_t>(me); i < items.size(); i += static_cast<std::size_t>(p)) {
    const train::EpisodeOutcome o = runner_.run(spsa, ask, items[i], theta);
    const WireOutcome w{o.total_reward, o.steps};
    const auto* bytes = reinterpret_cast<const unsigned char*>(&w);
    mine_.insert(mine_.end(), bytes, bytes + sizeof w);
  }

  // 3. Scalars back, to everyone, then put in item order.
  // Every rank knows the split (item i on rank i mod P), hence every rank's byte count.
  counts_.assign(static_cast<std::size_t>(p), 0);
  for (std::size_t r = 0; r < static_cast<std::size_t>(p); ++r)
    counts_[r] = (items.size() > r ? (items.size() - r + static_cast<std::size_t>(p) - 1) / static_cast<std::size_t>(p) : 0) *
                 sizeof(WireOutcome);
  comm_.allgatherv_known(mine_.data(), counts_, all_);
  std::size_t offset = 0;
  for (int r = 0; r < p; ++r) {
    const std::size_t n = counts_[static_cast<std::size_t>(r)] / sizeof(WireOutcome);
    for (std::size_t q = 0; q < n; ++q) {
      WireOutcome w;
      std::memcpy(&w, all_.data() + offset + q * sizeof w, sizeof w);
      out[static_cast<std::size_t>(r) + q * static_cast<std::size_t>(p)] = {w.total_reward, w.steps};
    }
    offset += counts_[static_cast<std::size_t>(r)];
  }
  account_balance(out);
  ++batches_;
}

void MpiEvaluator::replica_check(std::int64_t k, const Eigen::VectorXd& theta) {
  std::uint64_t mine = train::theta_hash(theta);
  // Test-only: a replica that drifted (train::FaultPlan).
  if (faults_.diverge_rank == comm_.rank() && k >= faults_.diverge_at) {
    Eigen::VectorXd drifted = theta;
    drifted[0] = std::nextafter(drifted[0], INFINITY);
    mine = train::theta_hash(drifted);
  }
  const std::vector<std::uint64_t> hashes = comm_.allgather(mine);
  std::string bad;
  for (std::size_t r = 1; r < hashes.size(); ++r)
    if (hashes[r] != hashes[0]) bad += (bad.empty() ? "" : ", ") + std::to_string(r);
  if (!bad.empty())
    throw std::runtime_error(fmt::format(
        "replica check failed at iteration {}: θ on rank(s) {} differs from rank 0 (hash {:016x})", k, bad, hashes[0]));
}

void MpiEvaluator::account_balance(std::span<const train::EpisodeOutcome> out) {
  const int p = comm_.size();
  std::vector<double> per_rank(static_cast<std::size_t>(p), 0.0);
  double total = 0.0;
  free_at_.assign(static_cast<std::size_t>(p), 0.0);
  for (std::size_t i = 0; i < out.size(); ++i) {
    const auto s = static_cast<double>(out[i].steps);
    per_rank[i % static_cast<std::size_t>(p)] += s;
    total += s;
    // A dynamic schedule hands item i to whichever rank frees up first.
    *std::min_element(free_at_.begin(), free_at_.end()) += s;
  }
  balance_.static_makespan += *std::max_element(per_rank.begin(), per_rank.end());
  balance_.greedy_makespan += *std::max_element(free_at_.begin(), free_at_.end());
  balance_.ideal_makespan += total / p;
  ++balance_.batches;
}

// Test-only: a rank that throws or dies at iteration k (train::FaultPlan).
void MpiEvaluator::maybe_inject_fault(std::int64_t k) const {
  if (faults_.fail_rank != comm_.rank() || faults_.fail_at != k) return;
  if (faults_.fail_by_kill) std::raise(SIGKILL);
  throw std::runtime_error(fmt::format("injected test failure at iteration {}", k));
}

}  // namespace spsarl::dist
