// A sweep's plan: the seed list, the runs in order, and the decision for one run's log.
#include <fmt/format.h>

#include <stdexcept>

#include "spsarl/config/config.hpp"
#include "spsarl/io/checkpoint.hpp"
#include "spsarl/io/run_log.hpp"
#include "spsarl/run/signals.hpp"
#include "spsarl/run/sweep.hpp"
#include "sweep_internal.hpp"

namespace spsarl::run {

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::uint64_t> out;
  auto number = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument(fmt::format("--seeds {}: '{}' is not a non-negative integer", text, s));
    return std::stoull(s);
  };
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::string part = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t dash = part.find('-');
    if (dash == std::string::npos) {
      out.push_back(number(part));
    } else {
      const auto lo = number(part.substr(0, dash)), hi = number(part.substr(dash + 1));
      if (hi < lo) throw std::invalid_argument(fmt::format("--seeds {}: empty range {}", text, part));
      for (auto s = lo; s <= hi; ++s) out.push_back(s);
    }
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<SweepRun> plan_sweep(const SweepOptions& o) {
  if (o.configs.empty()) throw std::invalid_argument("sweep: at least one --config is needed");
  const std::vector<std::uint64_t> seeds = parse_seeds(o.seeds);
  const std::vector<std::string> variants = o.variants.empty() ? std::vector<std::string>{""} : o.variants;
  std::vector<SweepRun> runs;
  for (const auto& c : o.configs)
    for (const auto& v : variants)
      for (const auto s : seeds)
        runs.push_back({c, v, s,
                        o.out_dir / fmt::format("{}{}-seed{}.h5", c.stem().string(), v.empty() ? "" : "-" + v, s)});
  // Logs are named after the config's file name: two configs of the same name would share logs.
  for (std::size_t a = 0; a < runs.size(); ++a)
    for (std::size_t b = a + 1; b < runs.size(); ++b)
      if (runs[a].out == runs[b].out)
        throw std::invalid_argument(fmt::format("sweep: {} and {} would both write {}; rename one of the configs",
                                                runs[a].config.string(), runs[b].config.string(), runs[a].out.string()));
  return runs;
}

namespace detail {

TrainOptions train_options(const SweepOptions& o, const SweepRun& r) {
  TrainOptions t;
  t.config = r.config;
  t.sets = o.sets;
  if (!r.variant.empty()) t.variant = r.variant;
  t.seed = r.seed;
  t.out = r.out;
  t.overwrite = o.overwrite;
  t.quiet = true;
  return t;
}

// The log at `out` is compared with the planned run's config hash, so a changed --set, another
// config file of the same name or an edited config is never mistaken for a finished run.
RunPlan plan_run(const SweepOptions& o, const TrainOptions& t, std::string& why) {
  if (stop_requested()) return RunPlan::kStop;
  if (o.overwrite) return RunPlan::kRun;
  std::error_code ec;
  const bool has_log = std::filesystem::exists(t.out, ec);
  const bool has_ckpt = std::filesystem::exists(io::checkpoint_sibling(t.out, ".ckpt"), ec);
  if (!has_log) return o.resume && has_ckpt ? RunPlan::kResume : RunPlan::kRun;
  io::RunContents log;
  std::string planned_hash;
  try {
    planned_hash = config::load_config(t.config, config_overrides(t)).hash();
    log = io::read_run(t.out);
  } catch (const std::exception& e) {
    why = e.what();
    return RunPlan::kConflict;
  }
  if (log.info.config_hash != planned_hash) {
    why = fmt::format("{} holds a run of another config (hash {}, this run's is {}); pass --overwrite or use another --out-dir",
                      t.out.string(), log.info.config_hash, planned_hash);
    return RunPlan::kConflict;
  }
  if (log.status == "completed") return RunPlan::kSkip;
  // A diverged run is final too: every draw is keyed, so running it again diverges again.
  if (log.status == "diverged") return RunPlan::kDiverged;
  if (o.resume) return has_ckpt ? RunPlan::kResume : RunPlan::kRestart;
  why = fmt::format("{} is an unfinished run ({}); pass --resume to continue it", t.out.string(), log.status);
  return RunPlan::kConflict;
}

}  // namespace detail
}  // namespace spsarl::run
