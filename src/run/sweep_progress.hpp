// The sweep's progress board (private to src/run): each rank group's root publishes the run it
// trains and its iteration; the sweep root reads them all for the progress display. Under MPI
// the board is a dist::CounterWindow over the world (one window for the whole sweep, like the
// run counter); serially it is a plain struct. Only the display reads it: nothing a run computes
// or logs depends on it.
#pragma once

#include <memory>

#include "spsarl/run/sweep.hpp"

namespace spsarl::dist {
class Communicator;
}

namespace spsarl::run::detail {

class ProgressBoard : public SweepProgressSource {
 public:
  /// Collective over `world` when it is given (every rank makes and destroys it at the same
  /// point); `group_size` as the groups were split.
  static std::unique_ptr<ProgressBoard> make(dist::Communicator* world, int group_size);
  /// Group root: its group starts run `index` at iteration `at` (0, or where a resume starts).
  virtual void start_run(std::size_t index, std::int64_t at) = 0;
  /// Group root: iterations done of its current run.
  virtual void iteration(std::int64_t done) = 0;
  /// Group root: run finished (trained or not), having trained `trained` iterations this sweep.
  virtual void end_run(std::int64_t trained) = 0;
  /// Group root: its group takes no more runs.
  virtual void group_done() = 0;
  /// Sweep root: every group has called group_done.
  [[nodiscard]] virtual bool all_done() = 0;
};

}  // namespace spsarl::run::detail
