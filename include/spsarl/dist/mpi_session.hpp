// MPI start-up, communicators and the failure path. No MPI type appears here: the rest of
// spsarl sees ranks, sizes and opaque communicators; only src/dist includes <mpi.h>.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace spsarl::dist {

/// True when this process was started by mpirun/mpiexec or srun (so MPI_Init is wanted).
bool launched_under_mpi() noexcept;

/// Bytes and messages this rank sent and received, counted around every MPI call.
struct WireStats {
  std::uint64_t bytes_sent = 0;
  std::uint64_t bytes_received = 0;
  std::uint64_t messages = 0;
};

/// An MPI communicator plus this rank's wire counters.
class Communicator {
 public:
  struct Impl;
  explicit Communicator(std::shared_ptr<Impl> impl) : impl_(std::move(impl)) {}
  [[nodiscard]] int rank() const noexcept;
  [[nodiscard]] int size() const noexcept;
  [[nodiscard]] const WireStats& stats() const noexcept;
  void reset_stats() noexcept;
  /// Splits into groups of consecutive ranks of `group_size` (the last may be smaller).
  [[nodiscard]] Communicator split_groups(int group_size) const;
  /// Gathers one value per rank on every rank (used for the replica check and statistics).
  [[nodiscard]] std::vector<std::uint64_t> allgather(std::uint64_t value);
  [[nodiscard]] std::vector<double> allgather(double value);
  /// Broadcast from `root` of `n` bytes.
  void broadcast(void* data, std::size_t n, int root);
  /// Every rank contributes `mine` (bytes); every rank receives the concatenation in rank order.
  /// Every rank already knows every rank's byte count (`counts`, in rank order), so this is one
  /// collective, with no count exchange.
  void allgatherv_known(const void* mine, std::span<const std::size_t> counts, std::vector<unsigned char>& all);
  /// Bitwise OR of every rank's `words`, in place on every rank (MPI_Allreduce, MPI_BOR): exact
  /// for any bit pattern, so words each written by one rank arrive unchanged. Counted as the
  /// words sent and received once (what any reduction algorithm must at least move).
  void allreduce_bor(std::span<std::uint64_t> words);
  void barrier();
  /// Like broadcast, but a waiting rank sleeps between polls instead of spinning, for ranks
  /// that have nothing to do until the root finishes (baselines are sequential).
  void broadcast_idle(void* data, std::size_t n, int root);
  Impl& impl() noexcept { return *impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

/// A shared run counter for sweeps (an MPI window on rank 0 of `world`, read with an atomic
/// fetch-and-add), so each rank group takes the next run the moment it is free. Collective:
/// every rank of `world` constructs and destroys it.
class RunDispenser {
 public:
  explicit RunDispenser(Communicator& world);
  ~RunDispenser();
  RunDispenser(const RunDispenser&) = delete;
  RunDispenser& operator=(const RunDispenser&) = delete;
  /// The next run index (0, 1, 2, ...); call from one rank per group and broadcast the answer.
  std::int64_t next();

 private:
  struct Window;
  std::unique_ptr<Window> window_;
  Communicator& world_;
};

/// The item counter of the dynamic schedule (`run.mpi_schedule = "dynamic"`): one 64-bit
/// counter in an MPI window on rank 0 of `comm`, never reset, read with MPI_Fetch_and_op inside
/// one passive-target epoch (MPI_Win_lock_all) that lasts as long as the dispenser, so a draw is
/// one atomic and one flush, without a lock round trip. Collective: every rank of `comm`
/// constructs and destroys it, at the same point of the protocol (never during set-up, where a
/// rank that failed early would leave the others waiting in MPI_Win_allocate).
class ItemDispenser {
 public:
  explicit ItemDispenser(Communicator& comm);
  ~ItemDispenser();
  ItemDispenser(const ItemDispenser&) = delete;
  ItemDispenser& operator=(const ItemDispenser&) = delete;
  /// The next ticket (0, 1, 2, ... over the dispenser's life, shared by all ranks).
  std::int64_t next();
  /// Counts a batch's `tickets` on the counter's rank only, as 8 bytes in and 8 out each: the
  /// total per batch is fixed (dist::TicketBook), while which rank drew how many depends on
  /// timing, so the wire figures stay reproducible.
  void account(std::int64_t tickets);

 private:
  struct Window;
  std::unique_ptr<Window> window_;
  Communicator& comm_;
};

/// MPI_Init in the constructor, MPI_Finalize in the destructor.
class Session {
 public:
  Session(int& argc, char**& argv);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  [[nodiscard]] Communicator world() const;
};

/// Prints "spsarl: rank R failed: MESSAGE" and aborts the whole job (MPI_Abort), so one failing
/// rank never leaves the others waiting in a collective.
[[noreturn]] void abort_job(const std::string& message, int exit_code = 1) noexcept;

}  // namespace spsarl::dist
