// The progress line of `spsarl train`: redrawn in place on a terminal, one plain line every few
// seconds otherwise, so logs of batch jobs stay readable.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <deque>

#include "spsarl/train/trainer.hpp"

namespace spsarl::app {

/// A trainer observer: it only prints, never stops the run.
class Progress final : public train::TrainerObserver {
 public:
  Progress(std::int64_t total_iterations, bool quiet, std::FILE* out = stderr);
  void on_iteration(const train::IterationStats& s, std::int64_t next_iteration,
                    const Eigen::VectorXd& theta_next) override;
  void finish();

 private:
  std::int64_t total_;
  bool quiet_;
  bool tty_;
  std::FILE* out_;
  std::deque<double> recent_;  // the last evaluation returns, for the running mean
  double recent_sum_ = 0.0;
  std::int64_t steps_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  std::chrono::steady_clock::time_point last_print_{};
  bool drew_ = false;
};

}  // namespace spsarl::app
