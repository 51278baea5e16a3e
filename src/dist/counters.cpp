// Shared counters on MPI windows (see counters.hpp for why a sweep keeps them on the world).
#include "dist/counters.hpp"

#include <mpi.h>

#include "communicator_impl.hpp"

namespace spsarl::dist {

struct CounterWindow::Window {
  MPI_Win win = MPI_WIN_NULL;
  std::int64_t* base = nullptr;
};

CounterWindow::CounterWindow(Communicator& comm, int slots, const char* purpose)
    : window_(std::make_unique<Window>()), slots_(slots) {
  const auto bytes = static_cast<MPI_Aint>(sizeof(std::int64_t)) * slots;
  check(MPI_Win_allocate(bytes, sizeof(std::int64_t), MPI_INFO_NULL, comm.impl().comm, &window_->base, &window_->win),
        purpose);
  for (int s = 0; s < slots; ++s) window_->base[s] = 0;
  comm.barrier();  // every counter is zero before anyone draws
  // NOCHECK: nobody ever takes an exclusive lock, so no lock messages are needed (with osc
  // pt2pt they would wait for the target's progress like any other request).
  check(MPI_Win_lock_all(MPI_MODE_NOCHECK, window_->win), "MPI_Win_lock_all");
}

CounterWindow::~CounterWindow() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (finalized || window_->win == MPI_WIN_NULL) return;
  MPI_Win_unlock_all(window_->win);
  MPI_Win_free(&window_->win);
}

std::int64_t CounterWindow::fetch_add(int rank, int slot, std::int64_t delta) {
  std::int64_t before = 0;
  check(MPI_Fetch_and_op(&delta, &before, MPI_INT64_T, rank, slot, MPI_SUM, window_->win), "MPI_Fetch_and_op");
  check(MPI_Win_flush(rank, window_->win), "MPI_Win_flush");
  return before;
}

void CounterWindow::store(int rank, int slot, std::int64_t value) {
  std::int64_t before = 0;
  check(MPI_Fetch_and_op(&value, &before, MPI_INT64_T, rank, slot, MPI_REPLACE, window_->win), "MPI_Fetch_and_op");
  check(MPI_Win_flush(rank, window_->win), "MPI_Win_flush");
}

RunDispenser::RunDispenser(Communicator& world)
    : window_(std::make_shared<CounterWindow>(
          world, 2,
          "MPI_Win_allocate (the sweep's run and item counters; on a TCP-only OpenMPI 4 cluster add "
          "--mca osc pt2pt)")),
      world_(world) {}

std::int64_t RunDispenser::next() {
  const std::int64_t index = window_->fetch_add(0, 0, 1);
  world_.impl().stats.bytes_sent += sizeof index;
  world_.impl().stats.bytes_received += sizeof index;
  ++world_.impl().stats.messages;
  return index;
}

void RunDispenser::lend_item_counter(Communicator& group) {
  group.impl().item_window = window_;
  group.impl().item_target = world_.rank() - group.rank();
  group.impl().item_slot = 1;
}

ItemDispenser::ItemDispenser(Communicator& comm) : comm_(comm) {
  if (auto lent = comm.impl().item_window.lock()) {
    window_ = std::move(lent);
    target_ = comm.impl().item_target;
    slot_ = comm.impl().item_slot;
    // The group's previous run left its count there; every draw of that run came before the
    // collective that ended its last batch, and none of this run's comes before the barrier.
    if (comm.rank() == 0) window_->store(target_, slot_, 0);
    comm.barrier();
  } else {
    window_ = std::make_shared<CounterWindow>(
        comm, 1,
        "MPI_Win_allocate (the dynamic schedule's item counter; on a TCP-only OpenMPI 4 cluster add "
        "--mca osc pt2pt, or set run.mpi_schedule = \"static\")");
  }
}

ItemDispenser::~ItemDispenser() = default;

std::int64_t ItemDispenser::next() { return window_->fetch_add(target_, slot_, 1); }

void ItemDispenser::account(std::int64_t tickets) {
  if (comm_.rank() != 0 || comm_.size() == 1) return;
  const auto t = static_cast<std::uint64_t>(tickets);
  comm_.impl().stats.bytes_received += t * sizeof(std::int64_t);
  comm_.impl().stats.bytes_sent += t * sizeof(std::int64_t);
  comm_.impl().stats.messages += t;
}

}  // namespace spsarl::dist
