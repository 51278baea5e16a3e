// The run's observers: log rows, θ_best, checkpoints, the fan-out.
#include "spsarl/run/observers.hpp"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace spsarl::run {

void ObserverList::on_iteration(const train::IterationStats& s, std::int64_t next_iteration,
                                const Eigen::VectorXd& theta_next) {
  for (train::TrainerObserver* o : observers_) o->on_iteration(s, next_iteration, theta_next);
}

bool ObserverList::should_stop() {
  bool stop = false;
  for (train::TrainerObserver* o : observers_) stop = o->should_stop() || stop;  // ask every one
  return stop;
}

void LogWriter::on_iteration(const train::IterationStats& s, std::int64_t, const Eigen::VectorXd&) {
  train::IterationStats row = s;
  row.wall_time += wall_offset_;
  log_.append(row);
  if (++since_flush_ >= flush_every_) flush();
}

void LogWriter::flush() {
  if (since_flush_ == 0) return;
  log_.flush();
  since_flush_ = 0;
}

BestThetaTracker::BestThetaTracker(io::BestTheta start, Eigen::Index dim, const env::ObservationStats* stats)
    : best_(std::move(start)), stats_(stats) {
  if (best_.found() && best_.theta.size() != dim)
    throw std::invalid_argument(
        fmt::format("θ_best has {} parameters, the run's θ {}", best_.theta.size(), dim));
  if (!best_.found()) best_.theta.setZero(dim);  // the one allocation; copied into from now on
}

void BestThetaTracker::on_iteration(const train::IterationStats& s, std::int64_t next_iteration,
                                    const Eigen::VectorXd& theta_next) {
  // A diverged iteration reports next_iteration == its own index: it did not happen.
  if (next_iteration != s.iteration + 1) return;
  best_.next_iteration = next_iteration;
  dirty_ = true;
  // NaN never counts; a tie keeps the earlier best.
  if (std::isnan(s.eval_return) || (best_.found() && !(s.eval_return > best_.eval_return))) return;
  if (theta_next.size() != best_.theta.size())
    throw std::logic_error(
        fmt::format("θ has {} parameters, θ_best {}", theta_next.size(), best_.theta.size()));
  best_.theta = theta_next;  // the same size: copied into the storage allocated up front
  if (stats_ != nullptr) {
    // Sized once: the statistics' dimension is fixed from the run's first batch on.
    best_.observation_stats.resize(static_cast<Eigen::Index>(env::ObservationStats::record_size(stats_->dim())));
    stats_->write({best_.observation_stats.data(), static_cast<std::size_t>(best_.observation_stats.size())});
  } else {
    best_.observation_stats.resize(0);
  }
  best_.iteration = s.iteration;
  best_.eval_return = s.eval_return;
  theta_dirty_ = true;
}

void BestThetaTracker::write(io::RunLog& log) {
  if (!dirty_) return;
  log.write_theta_best(best_, theta_dirty_);
  dirty_ = theta_dirty_ = false;
}

void Checkpointer::on_iteration(const train::IterationStats& s, std::int64_t next_iteration,
                                const Eigen::VectorXd&) {
  // A diverged iteration reports next_iteration == its own index: not a state to resume from.
  const bool resumable = next_iteration == s.iteration + 1;
  if (resumable && every_ > 0 && next_iteration % every_ == 0) save(next_iteration);
}

void Checkpointer::save(std::int64_t next_iteration) {
  if (next_iteration == last_saved_) return;  // e.g. the final one right after a periodic one
  if (best_ != nullptr && best_->best().next_iteration != next_iteration)
    throw std::logic_error(
        fmt::format("θ_best has seen the iterations before {}, the checkpoint is of {}",
                    best_->best().next_iteration, next_iteration));
  log_.flush();
  if (best_ != nullptr) best_->write(log_.log());
  io::Checkpoint c;
  static_cast<io::RunIdentity&>(c) = identity_;
  c.next_iteration = next_iteration;
  c.state = algorithm_.state();
  c.log_rows = log_.log().rows();
  if (const auto it = c.state.find("theta"); it != c.state.end()) c.theta_hash = train::theta_hash(it->second);
  {
    std::optional<BestThetaTracker::Loan> loan;
    if (best_ != nullptr) loan.emplace(*best_, c.best);
    io::save_checkpoint(path_, c);
  }
  last_saved_ = next_iteration;
}

}  // namespace spsarl::run
