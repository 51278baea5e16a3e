// A training run from options to outcome: agreed set-up across ranks, the observers, the final
// records (checkpoint, θ, status, wire figures) and the failure path.
#include "spsarl/run/run_session.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstring>

#include "fault_injection.hpp"
#include "run_setup.hpp"
#include "same_file.hpp"
#include "spsarl/core/owner_lock.hpp"
#include "spsarl/dist/mpi_evaluator.hpp"
#include "spsarl/dist/mpi_session.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/run/file_size_guard.hpp"
#include "spsarl/run/make_algorithm.hpp"
#include "spsarl/run/observers.hpp"
#include "spsarl/run/provenance.hpp"
#include "spsarl/run/signals.hpp"

namespace spsarl::run {

std::vector<std::string> config_overrides(const TrainOptions& o) {
  std::vector<std::string> overrides = o.sets;
  if (o.variant) overrides.push_back("spsa.variant=\"" + *o.variant + "\"");
  if (o.seed) overrides.push_back("run.seed=" + std::to_string(*o.seed));
  if (o.method) overrides.push_back("run.method=\"" + *o.method + "\"");
  return overrides;
}

std::vector<std::string> config_override_names(const TrainOptions& o) {
  std::vector<std::string> names;
  for (const auto& s : o.sets) names.push_back("--set " + s);
  if (o.variant) names.push_back("--variant " + *o.variant);
  if (o.seed) names.push_back("--seed " + std::to_string(*o.seed));
  if (o.method) names.push_back("--method " + *o.method);
  return names;
}

int exit_code(train::RunStatus status) noexcept {
  switch (status) {
    case train::RunStatus::kCompleted: return kExitOk;
    case train::RunStatus::kDiverged: return kExitDiverged;
    case train::RunStatus::kStopped: return kExitInterrupted;
  }
  return kExitError;
}

struct RunSession::State {
  TrainOptions options;
  dist::Communicator* comm = nullptr;
  bool root = true;
  config::Config config;
  AlgorithmBundle algo;
  std::optional<OwnerLock> lock;  // (root) declared before the log: released after it is closed
  std::optional<io::RunLog> log;
  std::optional<BestThetaTracker> best;  // (root) θ_best, written to the log and every checkpoint
  std::filesystem::path checkpoint_path;
  io::RunIdentity identity;
  double wall_time_offset = 0.0;  // a resumed run's wall_time continues from the checkpoint's row
  StartInfo start;
  bool nothing_to_do = false;         // a resume of a completed run: nothing is touched
  std::int64_t checkpoint_saved = -1;  // the iteration whose checkpoint is already at checkpoint_path
  detail::WireTotals wire;            // MPI figures of the earlier sessions, then of the whole run
};

namespace {

// The return range a custom environment's spec declares, as the run attributes env_return_min
// and env_return_max that the analysis scripts clip bands to (LOG_SCHEMA.md). Built-in
// environments declare none: the scripts know their ranges.
void write_declared_return_range(io::RunLog& log, const config::Config& c) {
  const auto e = env::make(c.env.id, env::Options{.max_episode_steps = c.env.max_episode_steps});
  if (const std::optional<env::ReturnRange> r = env::declared_return_range(*e)) {
    log.set_attribute("env_return_min", r->low);
    log.set_attribute("env_return_max", r->high);
  }
}

// The root's last set-up step: the log is created, or checked and reopened. A resume of a run
// that is complete touches nothing.
void open_log(RunSession::State& s, const std::optional<detail::ResumeSource>& resume) {
  const TrainOptions& o = s.options;
  // spsarl's own lock before the log is read or written: HDF5's flock is gone where
  // HDF5_USE_FILE_LOCKING=FALSE (Lustre, NFS), and a second writer must be refused all the same.
  s.lock.emplace(OwnerLock::acquire(o.out, "run log", &s.start.lock_note));
  io::RunInfo info;
  static_cast<io::RunIdentity&>(info) = s.identity;
  info.config_hash = s.config.hash();  // a resume keeps the log's own (kResume ignores it)
  info.config_toml = s.config.original_text;  // the file as written (the identity's is what was parsed)
  info.config_resolved_toml = s.config.resolved_toml();
  const std::int64_t ranks = s.comm != nullptr ? s.comm->size() : 1;
  info.session = current_session(o.command_line, ranks, resume ? resume->checkpoint.next_iteration : 0);
  info.layout = s.algo.algorithm->layout();
  info.theta_initial = s.algo.algorithm->theta_initial();
  if (!resume) {
    defer_stop_signals();  // files are about to change: a signal now means a clean stop
    s.log.emplace(detail::create_run_log(o, s.checkpoint_path, info));
    write_declared_return_range(*s.log, s.config);
    s.best->write(*s.log);  // an empty theta_best marks a log that tracks it (and flushes)
    return;
  }
  const detail::ResumeLogState st = detail::check_resume_log(o.out, *resume, s.config.run.iterations);
  s.start.resumed = true;
  s.start.resumed_at = resume->checkpoint.next_iteration;
  s.start.log_rows_found = st.rows_found;
  if (st.completed && s.start.forced_changes.empty()) {
    s.nothing_to_do = s.start.already_complete = true;
    return;
  }
  s.wall_time_offset = st.wall_time_offset;
  s.wire = st.prior_wire;
  defer_stop_signals();
  // Every change of the resume goes to a copy of the log, renamed over it once complete: a full
  // disk, a failed allocation or an HDF5 error on the way leaves the log as it was.
  try {
    io::RunLog log = detail::reopen_run_log(o.out, info, *resume, s.start.forced_changes);
    log.add_session(info.session);  // the run attributes keep the creating session's provenance
    s.best->write(log);             // the checkpoint's θ_best: the log may hold a later one (and flushes)
    log.publish();
    s.log.emplace(std::move(log));
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("{}; the resume stopped before it replaced {}, which is unchanged", e.what(), o.out.string()));
  }
}

// Every check, then (root) the log. Nothing on disk changes before the last step.
void prepare(RunSession::State& s) {
  const TrainOptions& o = s.options;
  const std::vector<std::string> overrides = config_overrides(o);
  if (o.out.empty()) throw std::runtime_error("--out RUN.h5 is required");
  check_train_options(o);
  s.checkpoint_path = o.checkpoint.empty() ? io::checkpoint_sibling(o.out, ".ckpt") : o.checkpoint;
  detail::check_output_path_lengths(o.out, s.checkpoint_path);
  // Every rank reads the checkpoint itself (shared filesystem): all restore the identical state
  // without a broadcast.
  std::optional<detail::ResumeSource> resume;
  if (o.resume) resume = detail::load_resume_source(o.resume_from.empty() ? s.checkpoint_path : o.resume_from);
  s.config = detail::resolve_config(o, overrides, config_override_names(o), resume);
  detail::check_output_paths(o.out, s.checkpoint_path);
  // The SPSARL_TEST_* fault plan (test-only; empty in production) decorates the evaluator here.
  const WrapEvaluator faults = detail::fault_injection(train::FaultPlan::from_environment());
  s.algo = make_algorithm(s.config, s.comm, [] { return stop_requested(); }, faults);
  s.identity = detail::make_identity(s.config, o.tag);
  s.start.run_name = s.identity.name;
  if (resume) s.start.forced_changes = detail::apply_resume(*resume, o.force, s.identity, *s.algo.algorithm);
  if (resume && detail::same_file(resume->path, s.checkpoint_path)) s.checkpoint_saved = resume->checkpoint.next_iteration;
  if (s.root) {
    const Eigen::Index dim = s.algo.algorithm->theta().size();
    s.best.emplace(resume ? detail::resume_best(*resume, dim) : io::BestTheta{}, dim,
                   s.algo.algorithm->observation_stats());
    open_log(s, resume);
  }
}

// Set-up errors are reported by the rank that found them, and every rank fails together:
// nothing has started, so no rank can be left waiting.
void agree(RunSession::State& s, const std::optional<std::string>& error) {
  if (s.comm == nullptr) {
    if (error) throw SetupError(*error, true);
    return;
  }
  // Bit 0: set-up succeeded; bit 1 (the root's): the run is already complete.
  const std::uint64_t mine = (error ? 0u : 1u) | (s.nothing_to_do ? 2u : 0u);
  const std::vector<std::uint64_t> flags = s.comm->allgather(mine);
  s.comm->reset_stats();  // the wire figures count the training protocol only
  s.nothing_to_do = (flags[0] & 2u) != 0;
  if (std::all_of(flags.begin(), flags.end(), [](std::uint64_t f) { return (f & 1u) == 1u; })) {
    defer_stop_signals();
    return;
  }
  if (!error) throw SetupError("", false);
  const bool report = s.root || (flags[0] & 1u) == 1u;
  throw SetupError(s.root ? *error : "rank " + std::to_string(s.comm->rank()) + ": " + *error, report);
}

// Gathers this session's wire figures, adds them to the run's totals and records those
// (collective over the run's ranks; the report is the root's).
std::optional<WireReport> gather_wire(dist::MpiEvaluator& mpi, detail::WireTotals& totals, io::RunLog* log,
                                      std::int64_t iterations) {
  dist::Communicator& comm = mpi.comm();
  const dist::WireStats mine = comm.stats();  // copied before the gathers below add to it
  const std::vector<std::uint64_t> sent = comm.allgather(mine.bytes_sent);
  const std::vector<std::uint64_t> received = comm.allgather(mine.bytes_received);
  if (comm.rank() != 0) return std::nullopt;
  totals.add(sent, received, iterations, mpi.balance());
  if (log != nullptr) totals.write(*log, comm.size());
  WireReport w;
  w.ranks = comm.size();
  for (const double b : totals.sent) w.sent.push_back(static_cast<std::uint64_t>(b));
  for (const double b : totals.received) w.received.push_back(static_cast<std::uint64_t>(b));
  w.root_bytes_per_iteration = totals.root_bytes_per_iteration();
  w.static_imbalance = totals.static_imbalance();
  w.dynamic_imbalance_estimate = totals.dynamic_imbalance();
  w.measured_imbalance = totals.measured_imbalance();
  w.schedule = mpi.schedule_name();
  return w;
}

// Before MPI_Abort, which runs no destructor: the log is closed and the lock file removed, so
// the next --resume finds neither a held file nor a lock to take over.
void release_files(RunSession::State& s) noexcept {
  try {
    s.log.reset();
  } catch (...) {
  }
  s.lock.reset();
}

}  // namespace

RunSession::RunSession(std::unique_ptr<State> state) : s_(std::move(state)) {}
RunSession::~RunSession() = default;

std::unique_ptr<RunSession> RunSession::open(const TrainOptions& options, dist::Communicator* comm) {
  auto s = std::make_unique<State>();
  s->options = options;
  s->comm = comm;
  s->root = comm == nullptr || comm->rank() == 0;
  std::optional<std::string> error;
  try {
    prepare(*s);
  } catch (const std::exception& e) {
    error = e.what();
  }
  try {
    agree(*s, error);
  } catch (const dist::RankTimeout& e) {
    dist::abort_job(e.what());  // a rank never reached the set-up's end: no rank may wait for it
  }
  return std::unique_ptr<RunSession>(new RunSession(std::move(s)));
}

const StartInfo& RunSession::start() const noexcept { return s_->start; }
bool RunSession::root() const noexcept { return s_->root; }
std::int64_t RunSession::total_iterations() const noexcept { return s_->config.run.iterations; }
const std::filesystem::path& RunSession::checkpoint_path() const noexcept { return s_->checkpoint_path; }

namespace {

RunOutcome train_loaded(RunSession::State& s, train::TrainerObserver* extra) {
  train::Algorithm& algorithm = *s.algo.algorithm;
  dist::MpiEvaluator* mpi = s.algo.mpi;
  const std::int64_t first_iteration = algorithm.next_iteration();  // > 0 after a resume
  // Under MPI the root's decision arrives with the iteration key, so every rank stops together.
  // The root also stops before its files reach `ulimit -f` (request_stop: under MPI the decision
  // travels with the next iteration key, as a signal's does).
  FileSizeGuard size_guard(s.options.out, s.checkpoint_path, algorithm.theta().size(), s.config.run.flush_every);
  const bool root = s.root;
  StopCondition stop([mpi, root, &size_guard] {
    if (root && size_guard.near_limit()) request_stop();
    return mpi != nullptr ? mpi->stop_requested() : stop_requested();
  });
  ObserverList observers;
  std::optional<LogWriter> writer;
  std::optional<Checkpointer> checkpointer;
  if (s.root) {
    writer.emplace(*s.log, s.config.run.flush_every, s.wall_time_offset);
    checkpointer.emplace(s.checkpoint_path, s.identity, algorithm, s.config.run.checkpoint_every,
                         *writer, &*s.best, s.checkpoint_saved);
    observers.add(*writer);
    observers.add(*s.best);  // before the checkpointer, which saves what it has seen
    observers.add(*checkpointer);
  }
  observers.add(stop);
  if (extra != nullptr) observers.add(*extra);
  const train::TrainResult r = algorithm.run(observers);
  RunOutcome out{.status = r.status, .message = r.message, .next_iteration = r.next_iteration,
                 .exit_code = exit_code(r.status), .wire = std::nullopt};
  if (r.status == train::RunStatus::kStopped && stop_signal() != 0) {
    if (const char* name = sigabbrev_np(stop_signal())) out.message += fmt::format(" by SIG{}", name);
  } else if (r.status == train::RunStatus::kStopped && mpi != nullptr && mpi->stop_requested_by() > 0) {
    out.message += fmt::format(" at the request of rank {} (a signal sent to that rank)", mpi->stop_requested_by());
  }
  if (r.status == train::RunStatus::kStopped && size_guard.reason()) out.message += ": " + *size_guard.reason();
  if (s.root) {
    // Rows first, then the checkpoint that refers to them, then the final status: if the
    // checkpoint cannot be written the log says "failed", not "completed".
    writer->flush();
    if (r.status != train::RunStatus::kDiverged) checkpointer->save(r.next_iteration);
    s.best->write(*s.log);  // unless the checkpoint just wrote it
    s.log->write_theta_final(algorithm.theta());
    // Observation normalisation: the statistics that standardise theta_final's inputs.
    if (const train::StateVectors state = algorithm.state();
        state.contains(train::SpsaAlgorithm::kObservationStats)) {
      const Eigen::VectorXd& v = state.at(train::SpsaAlgorithm::kObservationStats);
      s.log->write_vector(train::SpsaAlgorithm::kObservationStats, std::vector<double>(v.data(), v.data() + v.size()),
                          "count, observation units, squared observation units",
                          "observation normalisation of theta_final: count, the kept components' means, their sums "
                          "of squared deviations (env::ObservationStats)");
    }
    s.log->set_status(train::to_string(r.status), out.message, r.next_iteration);
  }
  if (mpi != nullptr)
    out.wire = gather_wire(*mpi, s.wire, s.root ? &*s.log : nullptr, r.next_iteration - first_iteration);
  if (s.root) s.log->flush();
  return out;
}

}  // namespace

RunOutcome RunSession::run(train::TrainerObserver* extra) {
  State& s = *s_;
  if (s.nothing_to_do) {
    RunOutcome done;
    done.next_iteration = s.start.resumed_at;
    done.already_complete = true;
    return done;
  }
  // A baseline under MPI runs on the root; the other ranks wait for its exit code.
  const bool idle_ranks = s.algo.mpi == nullptr && s.comm != nullptr && s.comm->size() > 1;
  if (idle_ranks && !s.root) {
    std::int64_t rc = kExitError;
    s.comm->broadcast_idle(&rc, sizeof rc, 0);
    RunOutcome idle;
    idle.exit_code = static_cast<int>(rc);
    return idle;
  }
  RunOutcome out;
  try {
    out = train_loaded(s, extra);
  } catch (const dist::RankTimeout& e) {
    // A silent rank: the job cannot go on, but nothing is wrong with the run. The log says
    // interrupted, and --resume continues from the last checkpoint exactly.
    const std::string message = std::string(e.what()) + "; resume with --resume";
    if (s.log) {
      try {
        s.log->set_status("interrupted", message, s.algo.algorithm->next_iteration());
        s.log->flush();
      } catch (...) {
      }
    }
    release_files(s);
    dist::abort_job(message, kExitInterrupted);  // ends the silent rank too
  } catch (const std::exception& e) {
    if (s.log) {
      try {
        s.log->set_status("failed", e.what(), s.algo.algorithm->next_iteration());
        s.log->flush();
      } catch (...) {
      }
    }
    if (s.comm != nullptr && s.comm->size() > 1) {
      release_files(s);
      dist::abort_job(e.what());
    }
    throw;
  }
  if (idle_ranks) {
    std::int64_t rc = out.exit_code;
    s.comm->broadcast_idle(&rc, sizeof rc, 0);
  }
  return out;
}

int train(const TrainOptions& options, dist::Communicator* comm, TrainReporter& reporter) {
  std::unique_ptr<RunSession> session;
  try {
    session = RunSession::open(options, comm);
  } catch (const SetupError& e) {
    if (e.report()) reporter.error(e.what());
    return kExitError;
  }
  reporter.started(*session, options);
  try {
    const RunOutcome outcome = session->run(reporter.progress(*session, options));
    reporter.finished(*session, options, outcome);
    return outcome.exit_code;
  } catch (const std::exception& e) {
    reporter.error(e.what());
    return kExitError;
  }
}

}  // namespace spsarl::run
