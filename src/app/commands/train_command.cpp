// `spsarl train`: config → trainer → HDF5 log, with progress, signals and exit codes.
#include "spsarl/app/train_command.hpp"

#include <fmt/format.h>

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <exception>

#include "spsarl/config/config.hpp"
#include "spsarl/app/progress.hpp"
#include "spsarl/io/run_log.hpp"
#include "spsarl/train/trainer.hpp"
#include "spsarl/version.hpp"

namespace spsarl::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// Writes every iteration to the run log and the progress line.
class LogObserver final : public train::TrainerObserver {
 public:
  LogObserver(io::RunLog& log, Progress& progress, std::int64_t flush_every)
      : log_(log), progress_(progress), flush_every_(flush_every) {}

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
  bool should_stop() override { return g_stop.load(); }

 private:
  io::RunLog& log_;
  Progress& progress_;
  std::int64_t flush_every_;
  std::int64_t since_flush_ = 0;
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

int run_train(const TrainOptions& o) {
  try {
    std::vector<std::string> overrides = o.sets;
    if (o.variant) overrides.push_back("spsa.variant=\"" + *o.variant + "\"");
    if (o.seed) overrides.push_back("run.seed=" + std::to_string(*o.seed));
    const config::Config cfg = config::load_config(o.config, overrides);
    if (o.out.empty()) throw std::runtime_error("--out RUN.h5 is required");

    train::Trainer trainer(cfg);
    io::RunInfo info{.name = run_name(cfg),
                     .config_toml = cfg.source_text,
                     .config_hash = cfg.hash(),
                     .spsarl_version = kVersion,
                     .seed = cfg.run.seed,
                     .method = cfg.run.method,
                     .variant = cfg.spsa.variant,
                     .resolved = cfg.resolved(),
                     .layout = trainer.layout(),
                     .theta_initial = trainer.theta_initial()};
    io::RunLog log = io::RunLog::open(o.out, info, o.overwrite ? io::OpenMode::kOverwrite : io::OpenMode::kCreate);
    log.set_status("running", "", 0);
    log.flush();

    g_stop.store(false);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);

    train::SerialEvaluator serial(cfg);
    train::Evaluator* evaluator = &serial;
    std::unique_ptr<NanInjector> injector;
    if (const char* at = std::getenv("SPSARL_TEST_NAN_AT")) {
      injector = std::make_unique<NanInjector>(serial, std::atoll(at));
      evaluator = injector.get();
    }

    Progress progress(cfg.run.iterations, o.quiet);
    LogObserver observer(log, progress, cfg.run.flush_every);
    const train::TrainResult r = trainer.run(*evaluator, observer);
    progress.finish();

    log.write_theta_final(trainer.theta());
    log.set_status(train::to_string(r.status), r.message, r.next_iteration);
    log.flush();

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
    fmt::print(stderr, "spsarl train: error: {}\n", e.what());
    return kExitError;
  }
}

}  // namespace spsarl::app
