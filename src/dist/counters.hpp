// Shared 64-bit counters in MPI windows: the sweep's run counter and the dynamic schedule's item
// counter. No MPI type appears here.
//
// Why a sweep keeps every counter on one window over the world communicator: OpenMPI 4.1's
// osc/rdma names a window's shared-memory backing file after the node, the job and the context id
// of the window's communicator, and the disjoint communicators made by one MPI_Comm_split can
// share a context id. Two rank groups on one node that each allocate a window then map the same
// file: one group's counter is the other's, and one group unlinks the other's file
// (open-mpi/ompi issues 7393 and 9492; fixed only after 4.1). spsarl detects what that does to a
// batch (dist::TicketBook, dist::take_outcomes throw), but a sweep in groups must not hit it, so
// no window is ever made over a group: the sweep lends each group a slot of its world window.
#pragma once

#include <cstdint>
#include <memory>

#include "spsarl/dist/mpi_session.hpp"

namespace spsarl::dist {

/// `slots` 64-bit counters per rank of `comm`, all starting at zero, changed only by atomic
/// fetch-and-op inside one passive-target epoch (MPI_Win_lock_all) that lasts as long as the
/// window, so a draw is one atomic and one flush, without a lock round trip. Collective: every
/// rank of `comm` constructs and destroys it at the same point of the protocol.
class CounterWindow {
 public:
  /// `purpose` names the window in the error message if MPI cannot make it.
  CounterWindow(Communicator& comm, int slots, const char* purpose);
  ~CounterWindow();
  CounterWindow(const CounterWindow&) = delete;
  CounterWindow& operator=(const CounterWindow&) = delete;
  /// Adds `delta` to counter (`rank`, `slot`) and returns its value before.
  std::int64_t fetch_add(int rank, int slot, std::int64_t delta);
  /// Sets counter (`rank`, `slot`) to `value` (atomically with respect to fetch_add).
  void store(int rank, int slot, std::int64_t value);

 private:
  struct Window;
  std::unique_ptr<Window> window_;
  int slots_;
};

/// A sweep's run counter (slot 0 on world rank 0), so each rank group takes the next run the
/// moment it is free, plus one item counter per group (slot 1 on the group's first rank), lent
/// to the group's dynamic-schedule evaluators. Collective over `world`.
class RunDispenser {
 public:
  explicit RunDispenser(Communicator& world);
  /// The next run index (0, 1, 2, ...); call from one rank per group and broadcast the answer.
  std::int64_t next();
  /// Lends `group` (made by world.split_groups, so its rank 0 is world rank
  /// world.rank() − group.rank()) its item counter; ItemDispensers over `group` then use it.
  void lend_item_counter(Communicator& group);

 private:
  std::shared_ptr<CounterWindow> window_;
  Communicator& world_;
};

/// The item counter of the dynamic schedule (`run.mpi_schedule = "dynamic"`): tickets 0, 1, 2,
/// ... over the dispenser's life, shared by the ranks of `comm`. It uses the counter a sweep lent
/// `comm` (reset to zero here), or else a window of its own over `comm`. Collective: every rank
/// of `comm` constructs and destroys it at the same point of the protocol (never during set-up,
/// where a rank that failed early would leave the others waiting in MPI_Win_allocate).
class ItemDispenser {
 public:
  explicit ItemDispenser(Communicator& comm);
  ~ItemDispenser();
  ItemDispenser(const ItemDispenser&) = delete;
  ItemDispenser& operator=(const ItemDispenser&) = delete;
  /// The next ticket.
  std::int64_t next();
  /// Counts a batch's `tickets` on the counter's rank only, as 8 bytes in and 8 out each: the
  /// total per batch is fixed (dist::TicketBook), while which rank drew how many depends on
  /// timing, so the wire figures stay reproducible.
  void account(std::int64_t tickets);

 private:
  std::shared_ptr<CounterWindow> window_;
  int target_ = 0, slot_ = 0;
  Communicator& comm_;
};

}  // namespace spsarl::dist
