// `spsarl train`: config → trainer → HDF5 log, with progress, signals, exit codes, periodic
// checkpoints and `--resume` (checks, log truncation, restore).
#include "spsarl/app/train_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>

#include "spsarl/config/config.hpp"
#include "spsarl/dist/mpi_evaluator.hpp"
#include "spsarl/app/progress.hpp"
#include "spsarl/io/checkpoint.hpp"
#include "spsarl/io/run_log.hpp"
#include "spsarl/train/algorithm.hpp"
#include "spsarl/train/make_algorithm.hpp"
#include "spsarl/train/trainer.hpp"
#include "spsarl/version.hpp"

namespace spsarl::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// Writes every iteration to the run log and the progress line, and the periodic checkpoints.
class LogObserver final : public train::TrainerObserver {
 public:
  struct Checkpointing {
    std::filesystem::path path;
    io::Checkpoint identity;  ///< run name, config, seed, ...: everything but the state
    const train::Algorithm* algorithm = nullptr;
    std::int64_t every = 0;
  };
  LogObserver(io::RunLog& log, Progress& progress, std::int64_t flush_every, dist::MpiEvaluator* mpi,
              Checkpointing checkpointing, double wall_time_offset)
      : log_(log), progress_(progress), flush_every_(flush_every), mpi_(mpi), ckpt_(std::move(checkpointing)),
        wall_offset_(wall_time_offset) {}

  void on_iteration(const train::IterationStats& s, std::int64_t next_iteration, const Eigen::VectorXd&) override {
    log_.append(io::IterationRecord{.iteration = s.iteration, .l_k = s.l_k, .c_k = s.c_k,
                                    .f_plus = s.f_plus, .f_minus = s.f_minus,
                                    .eval_return = s.eval_return, .eval_steps = s.eval_steps,
                                    .episode_steps = s.episode_steps, .wall_time = s.wall_time + wall_offset_,
                                    .active_block = s.active_block, .gradient_norm = s.gradient_norm});
    ++since_flush_;
    // A diverged iteration reports next_iteration == its own index: not a state to resume from.
    const bool resumable = next_iteration == s.iteration + 1;
    const bool checkpoint_due = resumable && ckpt_.every > 0 && next_iteration % ckpt_.every == 0;
    if (since_flush_ >= flush_every_ || checkpoint_due) flush();
    // The log is flushed first, so the log on disk always has at least the checkpoint's rows.
    if (checkpoint_due) save_checkpoint(next_iteration);
    progress_.update(s);
  }
  // Under MPI the root's decision arrives with the iteration key, so every rank stops together.
  bool should_stop() override { return mpi_ != nullptr ? mpi_->stop_requested() : g_stop.load(); }

  void flush() {
    log_.flush();
    since_flush_ = 0;
  }
  /// Writes the checkpoint of the algorithm's current state (which must be `next_iteration`'s).
  void save_checkpoint(std::int64_t next_iteration) {
    if (next_iteration == last_saved_) return;  // e.g. the final one right after a periodic one
    io::Checkpoint c = ckpt_.identity;
    c.next_iteration = next_iteration;
    c.state = ckpt_.algorithm->state();
    c.log_rows = log_.rows();
    if (const auto it = c.state.find("theta"); it != c.state.end()) c.theta_hash = train::theta_hash(it->second);
    io::save_checkpoint(ckpt_.path, c);
    last_saved_ = next_iteration;
  }

 private:
  io::RunLog& log_;
  Progress& progress_;
  std::int64_t flush_every_;
  std::int64_t since_flush_ = 0;
  dist::MpiEvaluator* mpi_;
  Checkpointing ckpt_;
  double wall_offset_;
  std::int64_t last_saved_ = -1;
};

// The non-root ranks of an MPI run: no log, the same stop decision as the root.
class NullObserver final : public train::TrainerObserver {
 public:
  explicit NullObserver(dist::MpiEvaluator* mpi) : mpi_(mpi) {}
  bool should_stop() override { return mpi_ != nullptr ? mpi_->stop_requested() : g_stop.load(); }

 private:
  dist::MpiEvaluator* mpi_;
};

// Test-only fault injection (SPSARL_TEST_NAN_AT=k): the first return of iteration k becomes NaN,
// so the divergence path can be tested end to end without a numerically broken config.
class NanInjector final : public train::Evaluator {
 public:
  NanInjector(train::Evaluator& inner, std::int64_t at) : inner_(inner), at_(at) {}
  void evaluate(const optim::Ask& ask, std::span<const train::WorkItem> items,
                const Eigen::VectorXd& theta, std::span<train::EpisodeOutcome> out) override {
    inner_.evaluate(ask, items, theta, out);
    for (std::size_t i = 0; i < items.size(); ++i)
      if (items[i].iteration == at_ && items[i].sign == train::Sign::kPlus) {
        out[i].total_reward = std::nan("");
        break;
      }
  }

 private:
  train::Evaluator& inner_;
  std::int64_t at_;
};

// "<task>-<variant>-seed<k>" for SPSA, "<task>-<method>-seed<k>" for a baseline (no variant).
std::string run_name(const config::Config& c) {
  const bool spsa = c.run.method == "spsa";
  return fmt::format("{}-{}-seed{}", c.run.name, spsa ? c.spsa.variant : c.run.method, c.run.seed);
}

// Keys whose values differ between the checkpoint's resolved config and this one, as
// "key: old -> new"; keys present on one side only are named too. kResumeFreeKeys are ignored.
std::vector<std::string> resume_config_diff(const std::vector<std::pair<std::string, std::string>>& saved,
                                            const std::vector<std::pair<std::string, std::string>>& now) {
  std::map<std::string, std::string> a(saved.begin(), saved.end()), b(now.begin(), now.end());
  std::set<std::string> keys;
  for (const auto& [k, v] : a) keys.insert(k);
  for (const auto& [k, v] : b) keys.insert(k);
  for (const char* k : kResumeFreeKeys) keys.erase(k);
  std::vector<std::string> out;
  for (const auto& k : keys) {
    const auto ia = a.find(k), ib = b.find(k);
    if (ia == a.end()) out.push_back(fmt::format("{}: (not in the checkpoint) -> {}", k, ib->second));
    else if (ib == b.end()) out.push_back(fmt::format("{}: {} -> (unknown key now)", k, ia->second));
    else if (ia->second != ib->second) out.push_back(fmt::format("{}: {} -> {}", k, ia->second, ib->second));
  }
  return out;
}

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

// An existing path we are about to write must be a regular file: never a device or directory.
void require_regular_or_absent(const std::filesystem::path& p, const char* what) {
  std::error_code ec;
  const auto st = std::filesystem::status(p, ec);
  if (st.type() != std::filesystem::file_type::not_found && st.type() != std::filesystem::file_type::regular &&
      !ec)
    throw std::runtime_error(fmt::format("{} {} exists and is not a regular file", what, p.string()));
  const auto dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(fmt::format("{} {}: directory {} does not exist", what, p.string(), dir.string()));
}

}  // namespace

namespace {

// Records and prints the wire figures of an MPI run: bytes per rank and per iteration.
void report_wire(dist::MpiEvaluator& mpi, io::RunLog* log, std::int64_t iterations, bool quiet) {
  dist::Communicator& comm = mpi.comm();
  const dist::WireStats mine = comm.stats();  // copied before the gathers below add to it
  const auto sent = comm.allgather(mine.bytes_sent);
  const auto received = comm.allgather(mine.bytes_received);
  if (comm.rank() != 0) return;
  std::vector<double> s(sent.begin(), sent.end()), r(received.begin(), received.end());
  const double per_iter = iterations > 0 ? static_cast<double>(sent[0] + received[0]) / static_cast<double>(iterations) : 0.0;
  const dist::BalanceStats& b = mpi.balance();
  if (log != nullptr) {
    log->write_vector("wire_bytes_sent_per_rank", s);
    log->write_vector("wire_bytes_received_per_rank", r);
    log->set_attribute("wire_root_bytes_per_iteration", per_iter);
    log->set_attribute("mpi_ranks", static_cast<double>(comm.size()));
    log->set_attribute("load_imbalance_static", b.static_imbalance());
    log->set_attribute("load_imbalance_dynamic_estimate", b.greedy_imbalance());
  }
  if (quiet) return;
  fmt::print("wire: {} ranks; root sent {} B and received {} B ({:.0f} B per iteration)\n", comm.size(), sent[0],
             received[0], per_iter);
  for (std::size_t q = 1; q < sent.size(); ++q)
    fmt::print("wire: rank {} sent {} B, received {} B\n", q, sent[q], received[q]);
  fmt::print("load balance (env steps): static split {:.3f}x ideal; a dynamic schedule would reach {:.3f}x\n",
             b.static_imbalance(), b.greedy_imbalance());
}

// Runs a loaded algorithm to its end: progress, log, checkpoints, final status and exit code.
int run_loaded(const TrainOptions& o, const config::Config& cfg, train::Algorithm& algo, dist::MpiEvaluator* mpi,
               dist::Communicator* comm, bool root, std::optional<io::RunLog>& log,
               const std::filesystem::path& ckpt_path, const io::Checkpoint& identity, double wall_time_offset);

}  // namespace

bool stop_requested() noexcept { return g_stop.load(); }

std::vector<std::string> config_overrides(const TrainOptions& o) {
  std::vector<std::string> overrides = o.sets;
  if (o.variant) overrides.push_back("spsa.variant=\"" + *o.variant + "\"");
  if (o.seed) overrides.push_back("run.seed=" + std::to_string(*o.seed));
  if (o.method) overrides.push_back("run.method=\"" + *o.method + "\"");
  return overrides;
}

int run_train(const TrainOptions& o, dist::Communicator* comm) {
  const bool root = comm == nullptr || comm->rank() == 0;
  config::Config cfg;
  std::unique_ptr<train::Evaluator> base;  // SPSA's episodes: here, or spread over the ranks
  dist::MpiEvaluator* mpi = nullptr;
  std::unique_ptr<train::Evaluator> injector;
  std::unique_ptr<train::Algorithm> algorithm;
  std::optional<io::RunLog> log;
  std::filesystem::path ckpt_path;
  io::Checkpoint identity;        // what every checkpoint of this run records besides the state
  double wall_time_offset = 0.0;  // a resumed run's wall_time continues from the checkpoint's row
  // Set-up errors (bad config, existing output, a checkpoint that does not fit) are reported by
  // the rank that found them, and every rank returns the same exit code: nothing has started,
  // so no rank can be left waiting. Every check runs before anything on disk is modified.
  bool ok = true;
  std::string error;
  try {
    const std::vector<std::string> overrides = config_overrides(o);
    if (o.out.empty()) throw std::runtime_error("--out RUN.h5 is required");
    ckpt_path = o.checkpoint.empty() ? io::checkpoint_sibling(o.out, ".ckpt") : o.checkpoint;

    // Resume: every rank reads the checkpoint itself (shared filesystem), so all restore the
    // identical state without a broadcast.
    std::optional<io::Checkpoint> resume;
    std::filesystem::path resume_path;
    if (o.resume) {
      resume_path = o.resume_from.empty() ? ckpt_path : o.resume_from;
      try {
        resume = io::load_checkpoint(resume_path);
      } catch (const io::CheckpointError& e) {
        // The previous checkpoint is kept for exactly this case.
        const auto prev = io::checkpoint_sibling(resume_path, ".prev");
        if (std::filesystem::is_regular_file(prev))
          throw std::runtime_error(fmt::format("{} (the previous checkpoint may still be good: --resume {})", e.what(),
                                               prev.string()));
        throw;
      }
    }
    if (!o.config.empty()) {
      cfg = config::load_config(o.config, overrides);
    } else if (resume) {
      // No --config: the checkpoint's own config (its text plus its recorded --set overrides).
      std::vector<std::string> all = resume->config_overrides;
      all.insert(all.end(), overrides.begin(), overrides.end());
      cfg = config::parse_config(resume->config_toml, "config of checkpoint " + resume_path.string(), all);
    } else {
      throw std::runtime_error("--config is required (it may be omitted only with --resume)");
    }
    require_regular_or_absent(o.out, "output");
    require_regular_or_absent(ckpt_path, "checkpoint");
    {
      // A checkpoint written over the log (or over the log's .tmp/.prev siblings) would destroy it.
      std::error_code ec;
      const auto canon = [&](const std::filesystem::path& p) { return std::filesystem::weakly_canonical(p, ec); };
      const auto out = canon(o.out);
      for (const auto& c : {ckpt_path, io::checkpoint_sibling(ckpt_path, ".tmp"), io::checkpoint_sibling(ckpt_path, ".prev")})
        if (canon(c) == out)
          throw std::runtime_error(fmt::format("--checkpoint {} would overwrite the log {}: choose another path",
                                               ckpt_path.string(), o.out.string()));
    }

    if (train::is_baseline(cfg.run.method)) {
      // Baselines learn from one episode at a time: nothing to spread over ranks (sweeps give
      // them parallelism across runs), so under MPI the root runs them and the others wait.
      algorithm = train::make_baseline(cfg);
    } else if (comm != nullptr) {
      auto m = std::make_unique<dist::MpiEvaluator>(cfg, *comm, [] { return g_stop.load(); });
      mpi = m.get();
      base = std::move(m);
    } else {
      base = std::make_unique<train::SerialEvaluator>(cfg);
    }
    if (!algorithm) {
      train::Evaluator* evaluator = base.get();
      if (const char* at = std::getenv("SPSARL_TEST_NAN_AT")) {
        injector = std::make_unique<NanInjector>(*base, std::atoll(at));
        evaluator = injector.get();
      }
      algorithm = std::make_unique<train::SpsaAlgorithm>(cfg, *evaluator);
    }
    identity.spsarl_version = kVersion;
    identity.run_name = run_name(cfg);
    identity.config_toml = cfg.source_text;
    identity.config_overrides = cfg.overrides;
    identity.config_hash = cfg.hash();
    identity.resolved_config = cfg.resolved();
    identity.seed = cfg.run.seed;
    identity.method = cfg.run.method;
    identity.variant = cfg.run.method == "spsa" ? cfg.spsa.variant : "";

    std::vector<std::string> forced_changes;
    if (resume) {
      const io::Checkpoint& c = *resume;
      // The run's identity is never forceable: a checkpoint of another run is refused outright.
      if (c.run_name != identity.run_name || c.seed != identity.seed || c.method != identity.method ||
          c.variant != identity.variant)
        throw std::runtime_error(fmt::format(
            "checkpoint {} belongs to another run: '{}' (seed {}, method {}, variant {}), not '{}' (seed {}, method "
            "{}, variant {})",
            resume_path.string(), c.run_name, c.seed, c.method, c.variant, identity.run_name, identity.seed,
            identity.method, identity.variant));
      // The log's config_hash is written once, at creation. Later checkpoints carry that hash, so a
      // resume that changed resume-free keys (or one forced with --force) can itself be resumed.
      identity.config_hash = c.config_hash;
      forced_changes = resume_config_diff(c.resolved_config, identity.resolved_config);
      if (!forced_changes.empty() && !o.force)
        throw std::runtime_error(fmt::format("the config differs from the one checkpoint {} was written with: {}; "
                                             "pass --force to resume with the new values",
                                             resume_path.string(), join(forced_changes, "; ")));
      if (c.log_rows != c.next_iteration)
        throw std::runtime_error(fmt::format("checkpoint {} is inconsistent: next iteration {} but {} log rows",
                                             resume_path.string(), c.next_iteration, c.log_rows));
      try {
        algorithm->restore(c.next_iteration, c.state);
      } catch (const std::exception& e) {
        throw std::runtime_error(fmt::format("checkpoint {} does not fit this config: {}", resume_path.string(), e.what()));
      }
    }

    if (root) {
      io::RunInfo info{.name = identity.run_name,
                       .config_toml = cfg.source_text,
                       .config_hash = cfg.hash(),
                       .spsarl_version = kVersion,
                       .seed = cfg.run.seed,
                       .method = cfg.run.method,
                       .variant = identity.variant,
                       .resolved = cfg.resolved(),
                       .layout = algorithm->layout(),
                       .theta_initial = algorithm->theta_initial()};
      if (resume) {
        const io::Checkpoint& c = *resume;
        if (!std::filesystem::exists(o.out))
          throw std::runtime_error(fmt::format("cannot resume: the run log {} does not exist", o.out.string()));
        const io::RunContents existing = io::read_run(o.out);
        if (existing.info.name != c.run_name)
          throw std::runtime_error(fmt::format("cannot resume: {} is the log of run '{}', the checkpoint is of '{}'",
                                               o.out.string(), existing.info.name, c.run_name));
        if (existing.info.config_hash != c.config_hash)
          throw std::runtime_error(fmt::format(
              "cannot resume: {} was written with config {} but checkpoint {} with config {} (a log of another run "
              "with the same name?)",
              o.out.string(), existing.info.config_hash, resume_path.string(), c.config_hash));
        const auto have = static_cast<std::int64_t>(existing.rows.size());
        if (have < c.next_iteration)
          throw std::runtime_error(fmt::format("cannot resume: {} has {} iteration rows, checkpoint {} needs {}",
                                               o.out.string(), have, resume_path.string(), c.next_iteration));
        if (c.next_iteration > 0)
          wall_time_offset = existing.rows[static_cast<std::size_t>(c.next_iteration - 1)].wall_time;
        // All checks passed: from here on the log is modified.
        log.emplace(io::RunLog::open(o.out, info, io::OpenMode::kResume));
        log->truncate(c.next_iteration);
        if (!forced_changes.empty()) log->set_attribute("resume_forced_config_changes", join(forced_changes, "; "));
        log->set_status("running", fmt::format("resumed at iteration {} from {}", c.next_iteration, resume_path.string()),
                        c.next_iteration);
        if (!o.quiet)
          fmt::print("spsarl train: resuming {} at iteration {} (log had {} rows, kept {})\n", identity.run_name,
                     c.next_iteration, have, c.next_iteration);
        for (const auto& d : forced_changes) fmt::print(stderr, "spsarl train: warning: --force: {}\n", d);
      } else {
        // A checkpoint already at our path belongs to an earlier run; keep it unless told.
        if (std::filesystem::exists(ckpt_path) && !o.overwrite)
          throw std::runtime_error(fmt::format("checkpoint {} exists; pass --resume to continue that run or "
                                               "--overwrite to start over",
                                               ckpt_path.string()));
        log.emplace(io::RunLog::open(o.out, info, o.overwrite ? io::OpenMode::kOverwrite : io::OpenMode::kCreate));
        if (o.overwrite) {
          std::error_code ec;
          std::filesystem::remove(ckpt_path, ec);
          std::filesystem::remove(io::checkpoint_sibling(ckpt_path, ".prev"), ec);
        }
        log->set_status("running", "", 0);
      }
      log->flush();
    }
  } catch (const std::exception& e) {
    error = e.what();
    ok = false;
  }
  if (comm != nullptr) {
    // A failure on any rank stops all of them; the root reports its own, others theirs.
    const std::vector<std::uint64_t> flags = comm->allgather(std::uint64_t{ok ? 1u : 0u});
    const bool all_ok = std::all_of(flags.begin(), flags.end(), [](std::uint64_t f) { return f == 1; });
    if (!ok && (root || flags[0] == 1)) fmt::print(stderr, "spsarl train: error: {}{}\n",
                                                   root ? "" : fmt::format("rank {}: ", comm->rank()), error);
    ok = all_ok;
    comm->reset_stats();  // the wire figures count the training protocol only
  } else if (!ok) {
    fmt::print(stderr, "spsarl train: error: {}\n", error);
  }
  if (!ok) return kExitError;

  const bool idle_rank = mpi == nullptr && comm != nullptr && comm->size() > 1;  // a baseline under MPI
  if (idle_rank && !root) {
    std::int64_t rc = kExitError;
    comm->broadcast_idle(&rc, sizeof rc, 0);
    return static_cast<int>(rc);
  }
  const int rc = run_loaded(o, cfg, *algorithm, mpi, comm, root, log, ckpt_path, identity, wall_time_offset);
  if (idle_rank) {
    std::int64_t r = rc;
    comm->broadcast_idle(&r, sizeof r, 0);
  }
  return rc;
}

namespace {

int run_loaded(const TrainOptions& o, const config::Config& cfg, train::Algorithm& algo, dist::MpiEvaluator* mpi,
               dist::Communicator* comm, bool root, std::optional<io::RunLog>& log,
               const std::filesystem::path& ckpt_path, const io::Checkpoint& identity, double wall_time_offset) {
  train::Algorithm* const algorithm = &algo;
  const std::int64_t first_iteration = algo.next_iteration();  // > 0 after a resume
  try {
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    Progress progress(cfg.run.iterations, o.quiet || !root);
    NullObserver null_observer(mpi);
    std::unique_ptr<LogObserver> log_observer;
    train::TrainerObserver* observer = &null_observer;
    if (root) {
      log_observer = std::make_unique<LogObserver>(
          *log, progress, cfg.run.flush_every, mpi,
          LogObserver::Checkpointing{.path = ckpt_path, .identity = identity, .algorithm = algorithm,
                                     .every = cfg.run.checkpoint_every},
          wall_time_offset);
      observer = log_observer.get();
    }
    const train::TrainResult r = algorithm->run(*observer);
    progress.finish();

    if (root) {
      // Rows first, then the checkpoint that refers to them, then the final status: if the
      // checkpoint cannot be written the log says "failed", not "completed".
      log_observer->flush();
      if (r.status != train::RunStatus::kDiverged) log_observer->save_checkpoint(r.next_iteration);
      log->write_theta_final(algorithm->theta());
      log->set_status(train::to_string(r.status), r.message, r.next_iteration);
    }
    if (mpi != nullptr) report_wire(*mpi, root ? &*log : nullptr, r.next_iteration - first_iteration, o.quiet);
    if (root) log->flush();
    if (!root) return r.status == train::RunStatus::kCompleted ? kExitOk
                      : r.status == train::RunStatus::kDiverged ? kExitDiverged : kExitInterrupted;

    switch (r.status) {
      case train::RunStatus::kCompleted:
        if (!o.quiet)
          fmt::print("spsarl train: {} iterations done; log written to {}, checkpoint {}\n", r.next_iteration,
                     o.out.string(), ckpt_path.string());
        return kExitOk;
      case train::RunStatus::kDiverged:
        fmt::print(stderr, "spsarl train: run diverged at {}; θ kept from before it, log in {}\n", r.message, o.out.string());
        return kExitDiverged;
      case train::RunStatus::kStopped:
        fmt::print(stderr, "spsarl train: interrupted ({}); log in {}; continue with --resume (checkpoint {})\n",
                   r.message, o.out.string(), ckpt_path.string());
        return kExitInterrupted;
    }
    return kExitError;
  } catch (const std::exception& e) {
    if (log) {
      try {
        log->set_status("failed", e.what(), algorithm ? algorithm->next_iteration() : 0);
        log->flush();
      } catch (...) {
      }
    }
    if (comm != nullptr && comm->size() > 1) dist::abort_job(e.what());
    fmt::print(stderr, "spsarl train: error: {}\n", e.what());
    return kExitError;
  }
}

}  // namespace

}  // namespace spsarl::app
