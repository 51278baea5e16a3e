// The MPI side of dist::Communicator, shared by the files of src/dist only (no MPI type leaves
// this folder).
#pragma once

#include <mpi.h>

#include <memory>

#include "spsarl/dist/mpi_session.hpp"

namespace spsarl::dist {

class CounterWindow;

struct Communicator::Impl {
  MPI_Comm comm = MPI_COMM_NULL;
  bool owned = false;
  int rank = 0;
  int size = 1;
  WireStats stats;
  // A sweep lends each rank group an item counter on its world window (RunDispenser): windows
  // over the groups themselves can collide in OpenMPI 4 (see counters.hpp). Empty otherwise.
  std::weak_ptr<CounterWindow> item_window;
  int item_target = 0;  // the counter's rank in the window's communicator
  int item_slot = 0;
  double deadline_s = 0.0;  // the collectives' deadline (set_deadline; 0: none)
  ~Impl() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (owned && !finalized) MPI_Comm_free(&comm);
  }
};

/// Throws std::runtime_error naming `what` and MPI's message when rc is not MPI_SUCCESS.
void check(int rc, const char* what);

/// Completes the non-blocking collective `req` within the communicator's deadline (or waits
/// for it without one); throws RankTimeout on expiry (deadline.cpp).
void wait_collective(Communicator::Impl& c, MPI_Request& req, const char* what);

}  // namespace spsarl::dist
