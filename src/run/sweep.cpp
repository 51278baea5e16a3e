// The sweep loop: rank groups, dynamic run assignment, one plan per run, one exit code.
#include "spsarl/run/sweep.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <thread>
#include <utility>

#include "dist/counters.hpp"
#include "spsarl/core/owner_lock.hpp"
#include "spsarl/dist/mpi_session.hpp"
#include "sweep_internal.hpp"
#include "sweep_manifest.hpp"
#include "sweep_progress.hpp"

namespace spsarl::run {
namespace {

// The plan's effect on the run's options; false: nothing to train. Updates `worst`.
bool apply_plan(RunPlan plan, TrainOptions& t, int& worst) {
  switch (plan) {
    case RunPlan::kStop:
    case RunPlan::kSkip:
      return false;
    case RunPlan::kDiverged:
      worst = std::max(worst, kExitDiverged);
      return false;
    case RunPlan::kConflict:
      worst = std::max(worst, kExitError);
      return false;
    case RunPlan::kResume:
      t.resume = true;
      return true;
    case RunPlan::kRestart:
      t.overwrite = true;  // killed before its first checkpoint: nothing to resume from
      return true;
    case RunPlan::kRun:
      return true;
  }
  return false;
}

// Results never depend on the group size (keyed randomness), so a layout other than the one
// asked for is a warning, not an error: the sweep is still correct, only its parallelism differs.
void warn_about_groups(const SweepOptions& o, dist::Communicator* world, SweepReporter& reporter) {
  const int ranks = world == nullptr ? 1 : world->size();
  if (o.group_size <= 1 || world == nullptr || world->rank() != 0) {
    if (world == nullptr && o.group_size > 1)
      reporter.sweep_warning(
          fmt::format("--group-size {} has no effect without an MPI launch (mpirun -np N); the "
                      "runs train one after another on 1 process",
                      o.group_size));
    return;
  }
  if (o.group_size > ranks)
    reporter.sweep_warning(fmt::format("--group-size {} is larger than the {} ranks: every run trains on all {} ranks",
                                       o.group_size, ranks, ranks));
  else if (ranks % o.group_size != 0)
    reporter.sweep_warning(fmt::format("--group-size {} does not divide the {} ranks: the last group has {} rank(s)",
                                       o.group_size, ranks, ranks % o.group_size));
}

// The root's checks before anything is written, then its writes: the output directory and the
// manifest. Returns false if the sweep must not start.
// `lock` is held until the sweep ends: a second sweep into the directory is refused instead of
// marking this one's live runs "interrupted".
bool prepare_on_root(const SweepOptions& o, std::vector<SweepRun>& runs, int ranks, SweepReporter& reporter,
                     std::optional<OwnerLock>& lock) {
  std::vector<std::string> problems = check_sweep(o, runs);
  if (problems.empty())
    if (auto m = detail::manifest_problem(o, runs)) problems.push_back(*m);
  for (const auto& m : problems) reporter.sweep_error(m);
  if (!problems.empty()) return false;
  try {
    std::filesystem::create_directories(o.out_dir);
    std::string note;
    lock.emplace(OwnerLock::acquire(o.out_dir / detail::kManifestName, "the sweep manifest", &note));
    if (!note.empty()) reporter.sweep_warning(note);
    if (o.extend && !std::filesystem::exists(o.out_dir / detail::kManifestName))
      reporter.sweep_warning(fmt::format("--extend: {} holds no sweep yet; starting one", o.out_dir.string()));
    if (const std::size_t n = detail::open_manifest(o, runs, ranks); n > 0)
      reporter.sweep_warning(
          fmt::format("{} run(s) of an earlier sweep into {} were still 'running' in its manifest "
                      "(that job was killed or ran out of time): marked 'interrupted'",
                      n, o.out_dir.string()));
  } catch (const std::exception& e) {
    reporter.sweep_error(e.what());
    return false;
  }
  return true;
}

// The root checks the whole plan before any run starts, and every rank learns whether it may
// go on, so none waits for a root that gave up. Every rank names the runs itself (the same
// config files on a shared filesystem), so no plan has to be sent.
std::optional<std::vector<SweepRun>> plan_on_all_ranks(const SweepOptions& o, dist::Communicator* world,
                                                       SweepReporter& reporter, std::optional<OwnerLock>& lock) {
  const bool root = world == nullptr || world->rank() == 0;
  std::vector<SweepRun> runs;
  std::uint64_t ok = 1;
  try {
    runs = plan_sweep(o);
  } catch (const std::exception& e) {
    if (root) reporter.sweep_error(e.what());
    ok = 0;
  }
  if (ok == 1 && root && !prepare_on_root(o, runs, world == nullptr ? 1 : world->size(), reporter, lock)) ok = 0;
  if (ok == 1 && !root) (void)check_sweep(o, runs);
  if (world != nullptr) world->broadcast(&ok, sizeof ok, 0);
  if (ok == 0) return std::nullopt;
  warn_about_groups(o, world, reporter);
  return runs;
}

// Publishes the group's iteration on the board, lets the sweep root redraw its display, and
// passes each iteration on to the console's own observer (if any).
class BoardObserver final : public train::TrainerObserver {
 public:
  BoardObserver(train::TrainerObserver* inner, detail::ProgressBoard& board, SweepReporter* root)
      : inner_(inner), board_(board), root_(root) {}
  void on_iteration(const train::IterationStats& s, std::int64_t next, const Eigen::VectorXd& theta) override {
    board_.iteration(next);
    if (inner_ != nullptr) inner_->on_iteration(s, next, theta);
    if (root_ != nullptr) root_->sweep_tick(board_);
  }
  bool should_stop() override { return inner_ != nullptr && inner_->should_stop(); }

 private:
  train::TrainerObserver* inner_;
  detail::ProgressBoard& board_;
  SweepReporter* root_;
};

// Passes everything on, keeps the last error and outcome of the current run for the manifest,
// and (on group roots) tells the board where the run is.
class RecordingReporter : public SweepReporter {
 public:
  explicit RecordingReporter(SweepReporter& inner) : inner_(inner) {}
  // Once the sweep is planned: group roots publish their runs, the sweep root also redraws.
  void attach(detail::ProgressBoard* board, std::int64_t current, bool group_root, bool sweep_root) {
    board_ = group_root ? board : nullptr;
    current_ = current;
    sweep_root_ = sweep_root;
  }
  void error(const std::string& m) override { last_ = m, inner_.error(m); }
  void started(const RunSession& s, const TrainOptions& t) override { inner_.started(s, t); }
  train::TrainerObserver* progress(const RunSession& s, const TrainOptions& t) override {
    train::TrainerObserver* inner = inner_.progress(s, t);
    started_at_ = s.start().resumed_at;
    if (board_ == nullptr) return inner;
    board_->start_run(static_cast<std::size_t>(current_), started_at_);
    observer_.emplace(inner, *board_, sweep_root_ ? &inner_ : nullptr);
    return &*observer_;
  }
  void finished(const RunSession& s, const TrainOptions& t, const RunOutcome& r) override {
    last_ = r.message;
    trained_ = r.already_complete ? 0 : std::max<std::int64_t>(0, r.next_iteration - started_at_);
    inner_.finished(s, t, r);
  }
  void sweep_error(const std::string& m) override { inner_.sweep_error(m); }
  void sweep_warning(const std::string& m) override { inner_.sweep_warning(m); }
  void planned(std::int64_t i, std::size_t n, const SweepRun& r, RunPlan p, const std::string& why) override {
    inner_.planned(i, n, r, p, why);
  }
  void trained(std::int64_t i, std::size_t n, const SweepRun& r, int rc) override { inner_.trained(i, n, r, rc); }
  void sweep_started(const std::vector<SweepRun>& runs) override { inner_.sweep_started(runs); }
  void sweep_tick(SweepProgressSource& source) override { inner_.sweep_tick(source); }
  void sweep_finished(const std::vector<SweepRun>& runs) override { inner_.sweep_finished(runs); }
  std::string take() { return std::exchange(last_, {}); }
  // The iterations the last run trained in this sweep (0 if it never started).
  std::int64_t take_trained() {
    observer_.reset();
    return std::exchange(trained_, 0);
  }

 private:
  SweepReporter& inner_;
  std::string last_;
  detail::ProgressBoard* board_ = nullptr;
  std::int64_t current_ = 0, started_at_ = 0, trained_ = 0;
  bool sweep_root_ = false;
  std::optional<BoardObserver> observer_;
};

const char* status_of_exit(int rc) {
  switch (rc) {
    case kExitOk:
      return "completed";
    case kExitDiverged:
      return "diverged";
    case kExitInterrupted:
      return "interrupted";
    default:
      return "failed";
  }
}

// The manifest entry a plan decision gives before training (nothing for kStop: still planned).
std::optional<std::pair<const char*, std::string>> status_of_plan(RunPlan plan, const std::string& why) {
  switch (plan) {
    case RunPlan::kSkip:
      return std::pair{"completed", std::string("completed earlier; not run again")};
    case RunPlan::kDiverged:
      return std::pair{"diverged", std::string("diverged earlier; not run again")};
    case RunPlan::kConflict:
      return std::pair{"failed", why};
    case RunPlan::kResume:
      return std::pair{"running", std::string("resumed from its checkpoint")};
    case RunPlan::kRestart:
      return std::pair{"running", std::string("restarted: it had no checkpoint yet")};
    case RunPlan::kRun:
      return std::pair{"running", std::string()};
    case RunPlan::kStop:
      return std::nullopt;
  }
  return std::nullopt;
}

// A manifest that cannot be updated costs no run: it is reported and the sweep's exit code says so.
void record(const SweepOptions& o, std::int64_t i, const char* status, const std::string& message,
            std::optional<int> rc, SweepReporter& reporter, int& worst) {
  try {
    detail::update_manifest(o.out_dir, static_cast<std::size_t>(i), status, message, rc);
  } catch (const std::exception& e) {
    reporter.sweep_error(e.what());
    worst = std::max(worst, kExitError);
  }
}

}  // namespace

int sweep(const SweepOptions& o, dist::Communicator* world, SweepReporter& outer) {
  RecordingReporter reporter(outer);
  std::optional<OwnerLock> lock;  // (sweep root) the directory's, for the whole sweep
  const std::optional<std::vector<SweepRun>> planned = plan_on_all_ranks(o, world, reporter, lock);
  if (!planned) return kExitError;
  const std::vector<SweepRun>& runs = *planned;
  std::optional<dist::Communicator> group_comm;
  std::optional<dist::RunDispenser> dispenser;
  if (world != nullptr) {
    world->barrier();  // the output directory exists before any group writes to it
    group_comm.emplace(world->split_groups(std::min(o.group_size, world->size())));
    dispenser.emplace(*world);
    dispenser->lend_item_counter(*group_comm);  // no window is ever made over a group (counters.hpp)
  }
  const bool group_root = !group_comm || group_comm->rank() == 0;
  const bool sweep_root = world == nullptr || world->rank() == 0;
  // Collective: made after the groups exist, destroyed (by every rank) when the sweep returns.
  const std::unique_ptr<detail::ProgressBoard> board = detail::ProgressBoard::make(world, o.group_size);
  if (sweep_root) reporter.sweep_started(runs);
  int worst = kExitOk;
  for (std::int64_t next = 0;;) {
    // Dynamic assignment: a group that finishes takes the next run. Each run's result does not
    // depend on which group trains it, only the order in which logs appear does.
    std::int64_t i = dispenser ? (group_root ? dispenser->next() : 0) : next++;
    if (group_comm) group_comm->broadcast(&i, sizeof i, 0);
    if (i >= static_cast<std::int64_t>(runs.size())) break;
    const SweepRun& r = runs[static_cast<std::size_t>(i)];
    TrainOptions t = detail::train_options(o, r);
    // The group root decides and tells its group, so no rank reads a file another is writing.
    std::string why;
    auto plan = static_cast<std::uint64_t>(group_root ? detail::plan_run(o, t, why) : RunPlan::kRun);
    if (group_comm) group_comm->broadcast(&plan, sizeof plan, 0);
    if (group_root) {
      reporter.planned(i, runs.size(), r, static_cast<RunPlan>(plan), why);
      if (const auto s = status_of_plan(static_cast<RunPlan>(plan), why))
        record(o, i, s->first, s->second, std::nullopt, reporter, worst);
    }
    if (static_cast<RunPlan>(plan) == RunPlan::kStop) break;
    if (!apply_plan(static_cast<RunPlan>(plan), t, worst)) {
      if (group_root) board->end_run(0);
      if (sweep_root) reporter.sweep_tick(*board);
      continue;
    }
    // Every rank hears its own run's errors (a set-up error names the rank that found it).
    (void)reporter.take();
    reporter.attach(board.get(), i, group_root, sweep_root);
    const int rc = train(t, group_comm ? &*group_comm : nullptr, reporter);
    const std::int64_t trained = reporter.take_trained();
    if (group_root) {
      reporter.trained(i, runs.size(), r, rc);
      record(o, i, status_of_exit(rc), reporter.take(), rc, reporter, worst);
      board->end_run(trained);
    }
    if (sweep_root) reporter.sweep_tick(*board);
    worst = std::max(worst, rc);
    if (rc == kExitInterrupted) break;  // SIGINT/SIGTERM stops the sweep, not just one run
  }
  if (group_root) board->group_done();
  // The sweep root keeps its display going until the last group is done (the collective below
  // would block it without a word).
  if (world != nullptr && sweep_root)
    while (!board->all_done()) {
      reporter.sweep_tick(*board);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
  if (world != nullptr) {
    // One exit code for the whole job: the worst of any run on any rank.
    const auto all = world->allgather(static_cast<std::uint64_t>(worst));
    for (auto v : all) worst = std::max(worst, static_cast<int>(v));
  }
  if (sweep_root) reporter.sweep_finished(runs);
  return worst;
}

}  // namespace spsarl::run
