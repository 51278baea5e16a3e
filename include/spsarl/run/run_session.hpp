// The run layer: one training run from its options to its exit code. A RunSession owns start
// and resume (every check before anything on disk changes), the run's identity, its log, its
// checkpoints and its stop condition; commands (`train`, each run of a `sweep`) only parse,
// call it and print what it reports.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "spsarl/run/options.hpp"
#include "spsarl/train/trainer.hpp"

namespace spsarl::dist {
class Communicator;
}

namespace spsarl::run {

/// What a session found at start-up, for the caller to report before training starts.
struct StartInfo {
  std::string run_name;
  bool resumed = false;
  std::int64_t resumed_at = 0;     ///< the first iteration of this session
  std::int64_t log_rows_found = 0;  ///< rows the log had before it was cut back to resumed_at
  std::vector<std::string> forced_changes;  ///< config keys --force accepted ("key: old -> new")
  bool already_complete = false;  ///< (root) a resume of a completed run: nothing will be touched
  std::string lock_note;          ///< (root) a stale lock of a dead process that was taken over
};

/// Wire figures of an MPI SPSA run (root only).
struct WireReport {
  int ranks = 0;
  std::vector<std::uint64_t> sent, received;  ///< bytes per rank
  double root_bytes_per_iteration = 0.0;
  double static_imbalance = 1.0, dynamic_imbalance_estimate = 1.0;
  double measured_imbalance = 1.0;  ///< of the schedule(s) the run used
  std::string schedule;             ///< run.mpi_schedule of this session
};

/// How a run ended.
struct RunOutcome {
  train::RunStatus status = train::RunStatus::kCompleted;
  std::string message;
  std::int64_t next_iteration = 0;
  int exit_code = kExitOk;
  std::optional<WireReport> wire;  ///< set on the root of an MPI SPSA run (totals over all sessions)
  bool already_complete = false;   ///< a resume of a completed run: nothing was run or written
};

/// A failure before any iteration ran. Under MPI every rank throws it together; `report` says
/// whether this rank should print it (the root prints its own error, another rank only one the
/// root did not have), so each error appears once.
class SetupError : public std::runtime_error {
 public:
  SetupError(const std::string& what, bool report) : std::runtime_error(what), report_(report) {}
  [[nodiscard]] bool report() const noexcept { return report_; }

 private:
  bool report_;
};

class RunSession {
 public:
  /// Every check and all set-up: the config (from --config or the checkpoint), the output
  /// paths, the algorithm, the resume checks, then (root) the log is created or reopened and
  /// cut back. Collective under MPI (`comm`): all ranks return, or all throw SetupError.
  static std::unique_ptr<RunSession> open(const TrainOptions& options, dist::Communicator* comm = nullptr);
  ~RunSession();
  RunSession(const RunSession&) = delete;
  RunSession& operator=(const RunSession&) = delete;

  [[nodiscard]] const StartInfo& start() const noexcept;
  [[nodiscard]] bool root() const noexcept;
  [[nodiscard]] std::int64_t total_iterations() const noexcept;
  [[nodiscard]] const std::filesystem::path& checkpoint_path() const noexcept;

  /// Trains to the end, calling `extra` (e.g. a progress line) after the run's own observers,
  /// then records the final checkpoint, θ, status and wire figures. A failure marks the log
  /// `failed`; under MPI it aborts the job (no rank may be left in a collective), serially it
  /// is rethrown.
  RunOutcome run(train::TrainerObserver* extra = nullptr);

  struct State;

 private:
  explicit RunSession(std::unique_ptr<State> state);
  std::unique_ptr<State> s_;
};

/// What a run has to say, for the command to print (the run layer itself prints nothing).
class TrainReporter {
 public:
  virtual ~TrainReporter() = default;
  /// A failure, in set-up or during the run, already phrased for the user.
  virtual void error(const std::string& message) { (void)message; }
  /// Set-up succeeded; training starts now (on every rank).
  virtual void started(const RunSession& session, const TrainOptions& options) { (void)session, (void)options; }
  /// An observer to add to the run (e.g. a progress line), or null.
  virtual train::TrainerObserver* progress(const RunSession& session, const TrainOptions& options) {
    (void)session, (void)options;
    return nullptr;
  }
  /// The run ended (on every rank).
  virtual void finished(const RunSession& session, const TrainOptions& options, const RunOutcome& outcome) {
    (void)session, (void)options, (void)outcome;
  }
};

/// `spsarl train`: opens a session, runs it, and returns the exit code, telling `reporter`
/// what happened. With `comm` (an MPI launch) every rank calls it; rank 0 writes the log.
int train(const TrainOptions& options, dist::Communicator* comm, TrainReporter& reporter);

/// The exit code of a run that ended with `status`.
[[nodiscard]] int exit_code(train::RunStatus status) noexcept;

}  // namespace spsarl::run
