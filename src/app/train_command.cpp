// `spsarl train` and `spsarl sweep`: the console side of the run layer. Everything a run or a
// sweep reports is printed here, in one voice ("spsarl train: ...", "sweep: ...").
#include "app/train_command.hpp"

#include <fmt/format.h>

#include <memory>
#include <optional>

#include "app/console.hpp"
#include "app/progress.hpp"
#include "app/sweep_display.hpp"
#include "spsarl/run/run_session.hpp"
#include "spsarl/run/sweep.hpp"

namespace spsarl::app {
namespace {

// What a run's exit code means, as the sweep console says it (an interrupted run is resumable,
// not failed; a diverged one is finished and its log says where).
const char* outcome(int rc) noexcept {
  switch (rc) {
    case run::kExitOk:
      return "done";
    case run::kExitInterrupted:
      return "interrupted (resume with --resume)";
    case run::kExitDiverged:
      return "diverged (see its log)";
    default:
      return "FAILED";
  }
}

void print_wire(const run::WireReport& w) {
  console::out("wire: {} ranks; root sent {} B and received {} B ({:.0f} B per iteration)\n", w.ranks, w.sent[0],
               w.received[0], w.root_bytes_per_iteration);
  for (std::size_t q = 1; q < w.sent.size(); ++q)
    console::out("wire: rank {} sent {} B, received {} B\n", q, w.sent[q], w.received[q]);
  console::out(
      "load balance (env steps): {} schedule {:.3f}x ideal; static split {:.3f}x, first-free-rank "
      "estimate {:.3f}x\n",
      w.schedule, w.measured_imbalance, w.static_imbalance, w.dynamic_imbalance_estimate);
}

// Prints what `spsarl train` (alone or as a run of a sweep) reports.
class ConsoleReporter : public run::SweepReporter {
 public:
  ConsoleReporter() = default;
  // Under mpirun the root's stdout is OpenMPI's pseudo-terminal even when mpirun's own stdout is
  // a file (measured), so a sweep under MPI always prints plain lines.
  ConsoleReporter(bool sweep, bool sweep_quiet, bool under_mpi)
      : prefix_(sweep ? "spsarl sweep" : "spsarl train"),
        sweep_quiet_(sweep_quiet),
        display_(under_mpi ? SweepDisplay(stdout, false) : SweepDisplay(stdout)) {}

  // In a sweep a run's error is the sweep's: one voice for everything `spsarl sweep` says.
  void error(const std::string& message) override {
    display_.clear();
    console::err("{}: error: {}\n", prefix_, message);
  }

  void started(const run::RunSession& session, const run::TrainOptions& o) override {
    const run::StartInfo& st = session.start();
    if (session.root() && !st.lock_note.empty()) console::err("{}: warning: {}\n", prefix_, st.lock_note);
    if (!session.root() || !st.resumed || st.already_complete) return;
    if (!o.quiet)
      console::out("spsarl train: resuming {} at iteration {} (log had {} rows, kept {})\n", st.run_name, st.resumed_at,
                   st.log_rows_found, st.resumed_at);
    for (const auto& d : st.forced_changes) console::err("spsarl train: warning: --force: {}\n", d);
  }

  train::TrainerObserver* progress(const run::RunSession& session, const run::TrainOptions& o) override {
    progress_.emplace(session.total_iterations(), o.quiet || !session.root());
    return &*progress_;
  }

  void finished(const run::RunSession& session, const run::TrainOptions& o, const run::RunOutcome& r) override {
    if (progress_) progress_->finish();
    progress_.reset();
    display_.clear();
    if (r.wire && !o.quiet) print_wire(*r.wire);
    if (!session.root()) return;
    if (r.already_complete) {
      if (!o.quiet)
        console::out("spsarl train: {} is already complete ({} iterations); nothing to do, nothing changed\n",
                     session.start().run_name, r.next_iteration);
      return;
    }
    const std::string ckpt = session.checkpoint_path().string();
    switch (r.status) {
      case train::RunStatus::kCompleted:
        if (!o.quiet)
          console::out("spsarl train: {} iterations done; log written to {}, checkpoint {}\n", r.next_iteration,
                       o.out.string(), ckpt);
        break;
      case train::RunStatus::kDiverged:
        console::err("spsarl train: run diverged at {}; θ kept from before it, log in {}\n", r.message, o.out.string());
        break;
      case train::RunStatus::kStopped:
        console::err("spsarl train: interrupted ({}); log in {}; continue with --resume (checkpoint {})\n", r.message,
                     o.out.string(), ckpt);
        break;
    }
  }

  void sweep_error(const std::string& message) override {
    display_.clear();
    console::err("spsarl sweep: error: {}\n", message);
  }
  void sweep_warning(const std::string& message) override {
    display_.clear();
    console::err("spsarl sweep: warning: {}\n", message);
  }

  void planned(std::int64_t i, std::size_t n, const run::SweepRun& r, run::RunPlan plan,
               const std::string& why) override {
    const std::string name = r.out.filename().string();
    if (plan != run::RunPlan::kRun && plan != run::RunPlan::kResume && plan != run::RunPlan::kStop) display_.clear();
    switch (plan) {
      case run::RunPlan::kSkip:
        if (!sweep_quiet_) console::out("sweep: run {}/{} {} -> already completed\n", i + 1, n, name);
        break;
      case run::RunPlan::kDiverged:
        if (!sweep_quiet_) console::out("sweep: run {}/{} {} -> diverged earlier (see its log)\n", i + 1, n, name);
        break;
      case run::RunPlan::kConflict:
        console::err("sweep: run {}/{} {} -> not run: {}\n", i + 1, n, name, why);
        break;
      case run::RunPlan::kRestart:
        if (!sweep_quiet_)
          console::out("sweep: run {}/{} {} -> no checkpoint yet, starting it again\n", i + 1, n, name);
        break;
      default:
        break;
    }
  }

  void trained(std::int64_t i, std::size_t n, const run::SweepRun& r, int rc) override {
    display_.clear();
    if (!sweep_quiet_)
      console::out("sweep: run {}/{} {} -> {} (exit {})\n", i + 1, n, r.out.filename().string(), outcome(rc), rc);
  }

  // The live display and the final table are the sweep root's, and --quiet has neither.
  void sweep_started(const std::vector<run::SweepRun>& runs) override {
    if (!sweep_quiet_) display_.start(runs);
  }
  void sweep_tick(run::SweepProgressSource& source) override {
    if (!sweep_quiet_) display_.tick(source);
  }
  void sweep_finished(const std::vector<run::SweepRun>& runs) override {
    if (!sweep_quiet_) display_.summary(run::summarize_sweep(runs));
  }

 private:
  const char* prefix_ = "spsarl train";
  bool sweep_quiet_ = false;
  std::optional<Progress> progress_;
  SweepDisplay display_;
};

}  // namespace

int run_train(const run::TrainOptions& options, dist::Communicator* comm) {
  ConsoleReporter reporter;
  return run::train(options, comm, reporter);
}

int run_sweep(const run::SweepOptions& options, dist::Communicator* world) {
  ConsoleReporter reporter(true, options.quiet, world != nullptr);
  return run::sweep(options, world, reporter);
}

}  // namespace spsarl::app
