// `spsarl train`: config → trainer → HDF5 log, with progress, signals and exit codes.
#include "spsarl/app/train_command.hpp"

#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <exception>
#include <memory>
#include <optional>

#include "spsarl/config/config.hpp"
#include "spsarl/dist/mpi_evaluator.hpp"
#include "spsarl/app/progress.hpp"
#include "spsarl/io/run_log.hpp"
#include "spsarl/train/algorithm.hpp"
#include "spsarl/train/trainer.hpp"
#include "spsarl/version.hpp"

namespace spsarl::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// Writes every iteration to the run log and the progress line.
class LogObserver final : public train::TrainerObserver {
 public:
  LogObserver(io::RunLog& log, Progress& progress, std::int64_t flush_every, dist::MpiEvaluator* mpi)
      : log_(log), progress_(progress), flush_every_(flush_every), mpi_(mpi) {}

  void on_iteration(const train::IterationStats& s, std::int64_t, const Eigen::VectorXd&) override {
    log_.append(io::IterationRecord{.iteration = s.iteration, .l_k = s.l_k, .c_k = s.c_k,
                                    .f_plus = s.f_plus, .f_minus = s.f_minus,
                                    .eval_return = s.eval_return, .eval_steps = s.eval_steps,
                                    .episode_steps = s.episode_steps, .wall_time = s.wall_time,
                                    .active_block = s.active_block, .gradient_norm = s.gradient_norm});
    if (++since_flush_ >= flush_every_) {
      log_.flush();
      since_flush_ = 0;
    }
    progress_.update(s);
  }
  // Under MPI the root's decision arrives with the iteration key, so every rank stops together.
  bool should_stop() override { return mpi_ != nullptr ? mpi_->stop_requested() : g_stop.load(); }

 private:
  io::RunLog& log_;
  Progress& progress_;
  std::int64_t flush_every_;
  std::int64_t since_flush_ = 0;
  dist::MpiEvaluator* mpi_;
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

std::string run_name(const config::Config& c) {
  return fmt::format("{}-{}-seed{}", c.run.name, c.spsa.variant, c.run.seed);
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

}  // namespace

int run_train(const TrainOptions& o, dist::Communicator* comm) {
  const bool root = comm == nullptr || comm->rank() == 0;
  config::Config cfg;
  std::unique_ptr<train::Evaluator> base;  // SPSA's episodes: here, or spread over the ranks
  dist::MpiEvaluator* mpi = nullptr;
  std::unique_ptr<train::Evaluator> injector;
  std::unique_ptr<train::Algorithm> algorithm;
  std::optional<io::RunLog> log;
  // Set-up errors (bad config, existing output) are reported once, by the root, and every rank
  // returns the same exit code: nothing has started, so no rank can be left waiting.
  bool ok = true;
  try {
    std::vector<std::string> overrides = o.sets;
    if (o.variant) overrides.push_back("spsa.variant=\"" + *o.variant + "\"");
    if (o.seed) overrides.push_back("run.seed=" + std::to_string(*o.seed));
    cfg = config::load_config(o.config, overrides);
    if (o.out.empty()) throw std::runtime_error("--out RUN.h5 is required");
    if (comm != nullptr) {
      auto m = std::make_unique<dist::MpiEvaluator>(cfg, *comm, [] { return g_stop.load(); });
      mpi = m.get();
      base = std::move(m);
    } else {
      base = std::make_unique<train::SerialEvaluator>(cfg);
    }
    train::Evaluator* evaluator = base.get();
    if (const char* at = std::getenv("SPSARL_TEST_NAN_AT")) {
      injector = std::make_unique<NanInjector>(*base, std::atoll(at));
      evaluator = injector.get();
    }
    algorithm = std::make_unique<train::SpsaAlgorithm>(cfg, *evaluator);
    if (root) {
      io::RunInfo info{.name = run_name(cfg),
                       .config_toml = cfg.source_text,
                       .config_hash = cfg.hash(),
                       .spsarl_version = kVersion,
                       .seed = cfg.run.seed,
                       .method = cfg.run.method,
                       .variant = cfg.spsa.variant,
                       .resolved = cfg.resolved(),
                       .layout = algorithm->layout(),
                       .theta_initial = algorithm->theta_initial()};
      log.emplace(io::RunLog::open(o.out, info, o.overwrite ? io::OpenMode::kOverwrite : io::OpenMode::kCreate));
      log->set_status("running", "", 0);
      log->flush();
    }
  } catch (const std::exception& e) {
    if (root) fmt::print(stderr, "spsarl train: error: {}\n", e.what());
    ok = false;
  }
  if (comm != nullptr) {
    std::uint64_t flag = ok ? 1 : 0;
    comm->broadcast(&flag, sizeof flag, 0);
    ok = flag == 1;
    comm->reset_stats();  // the wire figures count the training protocol only
  }
  if (!ok) return kExitError;

  try {
    g_stop.store(false);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    Progress progress(cfg.run.iterations, o.quiet || !root);
    NullObserver null_observer(mpi);
    std::unique_ptr<LogObserver> log_observer;
    train::TrainerObserver* observer = &null_observer;
    if (root) {
      log_observer = std::make_unique<LogObserver>(*log, progress, cfg.run.flush_every, mpi);
      observer = log_observer.get();
    }
    const train::TrainResult r = algorithm->run(*observer);
    progress.finish();

    if (root) {
      log->write_theta_final(algorithm->theta());
      log->set_status(train::to_string(r.status), r.message, r.next_iteration);
    }
    if (mpi != nullptr) report_wire(*mpi, root ? &*log : nullptr, r.next_iteration, o.quiet);
    if (root) log->flush();
    if (!root) return r.status == train::RunStatus::kCompleted ? kExitOk
                      : r.status == train::RunStatus::kDiverged ? kExitDiverged : kExitInterrupted;

    switch (r.status) {
      case train::RunStatus::kCompleted:
        if (!o.quiet) fmt::print("spsarl train: {} iterations done; log written to {}\n", r.next_iteration, o.out.string());
        return kExitOk;
      case train::RunStatus::kDiverged:
        fmt::print(stderr, "spsarl train: run diverged at {}; θ kept from before it, log in {}\n", r.message, o.out.string());
        return kExitDiverged;
      case train::RunStatus::kStopped:
        fmt::print(stderr, "spsarl train: interrupted ({}); log in {}\n", r.message, o.out.string());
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

}  // namespace spsarl::app
