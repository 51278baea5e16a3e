// The MPI figures of a run summed over all its sessions (private to src/run): a resumed run
// adds this session's bytes and load-balance makespans to those its log already holds, so
// `wire_*` and `load_imbalance_*` describe the whole run, not the last segment.
#pragma once

#include <cstdint>
#include <vector>

#include "spsarl/dist/mpi_evaluator.hpp"
#include "spsarl/runlog/run_log.hpp"

namespace spsarl::run::detail {

struct WireTotals {
  std::vector<double> sent, received;  ///< bytes per rank (segments with fewer ranks add zeros)
  double iterations = 0.0;             ///< iterations run under MPI
  double static_makespan = 0.0, ideal_makespan = 0.0, dynamic_makespan = 0.0;  ///< env steps
  double measured_makespan = 0.0;  ///< env steps of the busiest rank under the schedule(s) in force

  /// The totals a log recorded (empty for a log without them, e.g. of a serial run).
  static WireTotals from_log(const io::RunContents& log);
  /// Adds one session's figures.
  void add(const std::vector<std::uint64_t>& sent_now, const std::vector<std::uint64_t>& received_now,
           std::int64_t iterations_now, const dist::BalanceStats& balance);
  [[nodiscard]] double root_bytes_per_iteration() const;
  [[nodiscard]] double static_imbalance() const { return ideal_makespan > 0 ? static_makespan / ideal_makespan : 1.0; }
  [[nodiscard]] double dynamic_imbalance() const {
    return ideal_makespan > 0 ? dynamic_makespan / ideal_makespan : 1.0;
  }
  [[nodiscard]] double measured_imbalance() const {
    return ideal_makespan > 0 ? measured_makespan / ideal_makespan : 1.0;
  }
  /// Records the totals (and the ratios derived from them) in the log.
  void write(io::RunLog& log, int ranks) const;
};

}  // namespace spsarl::run::detail
