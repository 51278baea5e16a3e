// Composable hooks of a training run, in the style of ensmallen's callbacks: a log writer, the
// θ_best tracker, a checkpointer and a stop condition, fanned out by ObserverList (the CLI adds
// its progress line the same way). Each does one job; any of them can stop the run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>

#include "spsarl/checkpoint/checkpoint.hpp"
#include "spsarl/core/best_theta.hpp"
#include "spsarl/runlog/run_log.hpp"
#include "spsarl/train/algorithm.hpp"
#include "spsarl/train/trainer.hpp"

namespace spsarl::run {

/// Calls every observer in the order added; the run stops when any of them asks to.
class ObserverList final : public train::TrainerObserver {
 public:
  void add(train::TrainerObserver& o) { observers_.push_back(&o); }
  void on_iteration(const train::IterationStats& s, std::int64_t next_iteration,
                    const Eigen::VectorXd& theta_next) override;
  bool should_stop() override;

 private:
  std::vector<train::TrainerObserver*> observers_;
};

/// Appends every iteration to the run log and flushes every `flush_every` rows. A resumed run's
/// wall_time continues from the checkpoint's row (`wall_time_offset`).
class LogWriter final : public train::TrainerObserver {
 public:
  LogWriter(io::RunLog& log, std::int64_t flush_every, double wall_time_offset)
      : log_(log), flush_every_(flush_every), wall_offset_(wall_time_offset) {}
  void on_iteration(const train::IterationStats& s, std::int64_t next_iteration,
                    const Eigen::VectorXd& theta_next) override;
  /// Writes the rows appended since the last flush to disk (nothing if there are none).
  void flush();
  [[nodiscard]] io::RunLog& log() noexcept { return log_; }

 private:
  io::RunLog& log_;
  std::int64_t flush_every_;
  double wall_offset_;
  std::int64_t since_flush_ = 0;
};

/// Tracks θ_best (io::BestTheta: the θ_{k+1} of the highest eval_return so far, ties keeping
/// the earliest, NaN never counting) in one vector allocated up front: a new best is copied into
/// it, so no iteration allocates. Must see every row (add it before the Checkpointer, which
/// saves its state, so a checkpoint of iteration k+1 includes row k).
class BestThetaTracker final : public train::TrainerObserver {
 public:
  /// Continues from `start` (a new run's empty BestTheta, or a checkpoint's), with its θ sized to
  /// `dim` parameters now. `stats`: the algorithm's live observation statistics
  /// (train::Algorithm::observation_stats), copied beside each new θ_best; null without.
  BestThetaTracker(io::BestTheta start, Eigen::Index dim, const env::ObservationStats* stats = nullptr);
  void on_iteration(const train::IterationStats& s, std::int64_t next_iteration,
                    const Eigen::VectorXd& theta_next) override;
  /// Writes θ_best to `log` (which then flushes), unless it has not changed since the last write.
  void write(io::RunLog& log);
  [[nodiscard]] const io::BestTheta& best() const noexcept { return best_; }

  /// θ_best moved into `slot` (its vector's storage, not a copy: a checkpoint of θ_best needs no
  /// second θ in memory) for as long as the Loan lives, then moved back.
  class Loan {
   public:
    Loan(BestThetaTracker& tracker, std::optional<io::BestTheta>& slot) : tracker_(tracker), slot_(slot) {
      slot_ = std::move(tracker_.best_);
    }
    ~Loan() {
      tracker_.best_ = std::move(*slot_);
      slot_.reset();
    }
    Loan(const Loan&) = delete;
    Loan& operator=(const Loan&) = delete;

   private:
    BestThetaTracker& tracker_;
    std::optional<io::BestTheta>& slot_;
  };

 private:
  io::BestTheta best_;
  const env::ObservationStats* stats_;
  bool dirty_ = true;        // not yet written to the log since it changed
  bool theta_dirty_ = true;  // the values too (not only next_iteration)
};

/// Saves a checkpoint every `every` iterations. The log is flushed first (rows, and θ_best when
/// tracked), so the log on disk always has at least what the checkpoint refers to.
class Checkpointer final : public train::TrainerObserver {
 public:
  /// `best`: the run's θ_best tracker, saved in every checkpoint (null: none is saved).
  /// `already_saved`: the iteration whose checkpoint is already at `path` (a resume from it), so
  /// stopping right away does not rewrite it and rotate the only good one into `.prev`.
  Checkpointer(std::filesystem::path path, io::RunIdentity identity, const train::Algorithm& algorithm,
               std::int64_t every, LogWriter& log, BestThetaTracker* best, std::int64_t already_saved = -1)
      : path_(std::move(path)),
        identity_(std::move(identity)),
        algorithm_(algorithm),
        every_(every),
        log_(log),
        best_(best),
        last_saved_(already_saved) {}
  void on_iteration(const train::IterationStats& s, std::int64_t next_iteration,
                    const Eigen::VectorXd& theta_next) override;
  /// Writes the checkpoint of the algorithm's current state (which must be `next_iteration`'s);
  /// a second call for the same iteration does nothing.
  void save(std::int64_t next_iteration);
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
  io::RunIdentity identity_;
  const train::Algorithm& algorithm_;
  std::int64_t every_;
  LogWriter& log_;
  BestThetaTracker* best_;
  std::int64_t last_saved_;
};

/// Stops the run when `condition` says so (a signal, the root's decision under MPI, a budget).
class StopCondition final : public train::TrainerObserver {
 public:
  explicit StopCondition(std::function<bool()> condition) : condition_(std::move(condition)) {}
  bool should_stop() override { return condition_(); }

 private:
  std::function<bool()> condition_;
};

}  // namespace spsarl::run
