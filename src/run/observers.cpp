// The run's observers: log rows, checkpoints, the fan-out.
#include "spsarl/run/observers.hpp"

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

void Checkpointer::on_iteration(const train::IterationStats& s, std::int64_t next_iteration,
                                const Eigen::VectorXd&) {
  // A diverged iteration reports next_iteration == its own index: not a state to resume from.
  const bool resumable = next_iteration == s.iteration + 1;
  if (resumable && every_ > 0 && next_iteration % every_ == 0) save(next_iteration);
}

void Checkpointer::save(std::int64_t next_iteration) {
  if (next_iteration == last_saved_) return;  // e.g. the final one right after a periodic one
  log_.flush();
  io::Checkpoint c;
  static_cast<io::RunIdentity&>(c) = identity_;
  c.next_iteration = next_iteration;
  c.state = algorithm_.state();
  c.log_rows = log_.log().rows();
  if (const auto it = c.state.find("theta"); it != c.state.end()) c.theta_hash = train::theta_hash(it->second);
  io::save_checkpoint(path_, c);
  last_saved_ = next_iteration;
}

}  // namespace spsarl::run
