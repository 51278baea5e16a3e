// The live progress of `spsarl sweep` on the sweep root: runs done, running and left, each
// running run's iteration and an ETA; redrawn in place on a terminal (a few times a second),
// one plain line every ten seconds otherwise (a batch job's log gets no carriage returns or
// escape codes). It ends with a table of every run's final score. Best effort, like all console
// output: it only reads what the sweep publishes and never changes a run.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "spsarl/run/sweep.hpp"

namespace spsarl::app {

class SweepDisplay {
 public:
  /// `tty`: redraw in place (default: whether `out` is a terminal).
  explicit SweepDisplay(std::FILE* out = stdout);
  SweepDisplay(std::FILE* out, bool tty);
  /// The plan: names and iteration counts, and the clock of the ETA starts.
  void start(const std::vector<run::SweepRun>& runs);
  /// Reads `source` and prints, if it is time to.
  void tick(run::SweepProgressSource& source);
  /// Removes the redrawn block (before any other line is printed on the terminal).
  void clear();
  /// Clears the display and prints the final table.
  void summary(const std::vector<run::SweepSummaryRow>& rows);

  /// The progress as text lines (the first: counts and ETA; then one per running run), at
  /// `elapsed` seconds since start.
  [[nodiscard]] std::vector<std::string> lines(const run::SweepProgress& p, double elapsed) const;
  /// "42s", "12m05s", "3h07m".
  [[nodiscard]] static std::string duration(double seconds);

 private:
  std::FILE* out_;
  bool tty_;
  std::vector<std::string> names_;
  std::vector<std::int64_t> iterations_;
  std::vector<std::int64_t> remaining_from_;  // iterations of runs i, i+1, ... (one more: 0)
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_{};
  bool printed_ = false;
  std::size_t drawn_ = 0;  // lines of the block on the terminal now
};

}  // namespace spsarl::app
