// `spsarl train`: options and entry point.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace spsarl::dist {
class Communicator;
}

namespace spsarl::app {

struct TrainOptions {
  std::filesystem::path config;
  std::vector<std::string> sets;        ///< --set section.key=value, in order
  std::optional<std::string> variant;   ///< --variant (same as --set spsa.variant=...)
  std::optional<std::uint64_t> seed;    ///< --seed (same as --set run.seed=...)
  std::optional<std::string> method;    ///< --method (same as --set run.method=...)
  std::filesystem::path out;            ///< --out RUN.h5
  bool overwrite = false;
  bool quiet = false;
  /// --checkpoint PATH; empty: `<out>.ckpt` beside the log.
  std::filesystem::path checkpoint;
  /// --resume [CKPT]: continue the run from a checkpoint (`resume_from` empty: the default one).
  bool resume = false;
  std::filesystem::path resume_from;
  /// --force: resume even though the config differs from the checkpoint's (the run's identity,
  /// i.e. name, seed, method and variant, must still match).
  bool force = false;
};

/// Exit codes, documented in the README.
inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;      ///< bad input, I/O failure
inline constexpr int kExitUsage = 2;      ///< command-line syntax (CLI11)
inline constexpr int kExitDiverged = 3;   ///< a NaN/inf return stopped the run; the log says where
inline constexpr int kExitInterrupted = 130;

/// Config keys that change how a run is written, never what it computes: a resume may change
/// them without --force.
inline constexpr const char* kResumeFreeKeys[] = {"run.flush_every", "run.checkpoint_every", "run.hash_check_every"};

/// The config overrides the options stand for: the --set list, then --variant, --seed and
/// --method as `spsa.variant`, `run.seed` and `run.method` assignments.
std::vector<std::string> config_overrides(const TrainOptions& options);

/// True once SIGINT or SIGTERM arrived during a run (a sweep stops launching runs then).
bool stop_requested() noexcept;

/// Runs `spsarl train`. With `comm` (an MPI launch) every rank calls it; rank 0 writes the log.
int run_train(const TrainOptions& options, dist::Communicator* comm = nullptr);

}  // namespace spsarl::app
