// A sweep's plan: the seed list, the runs in order, and the decision for one run's log.
#include <fmt/format.h>

#include <map>
#include <set>
#include <stdexcept>
#include <utility>

#include "spsarl/config/config.hpp"
#include "spsarl/io/checkpoint.hpp"
#include "spsarl/io/run_log.hpp"
#include "spsarl/run/signals.hpp"
#include "spsarl/run/sweep.hpp"
#include "sweep_internal.hpp"

namespace spsarl::run {

namespace {

// One item of --seeds: "7" or "0-9", as the first seed and the count (a range is counted, never
// enumerated, so a huge one is refused before anything is allocated).
std::pair<std::uint64_t, std::uint64_t> seed_item(const std::string& text, const std::string& part) {
  const auto seed = [](const std::string& s) { return parse_seed("--seeds", s); };
  const std::size_t dash = part.find('-');
  if (dash == std::string::npos) return {seed(part), 1};
  const std::uint64_t lo = seed(part.substr(0, dash)), hi = seed(part.substr(dash + 1));
  if (hi < lo) throw std::invalid_argument(fmt::format("--seeds {}: empty range {}", text, part));
  if (hi - lo >= kMaxSweepRuns)
    throw std::invalid_argument(fmt::format("--seeds {}: the range {} has {} seeds, more than the {} runs a sweep may "
                                            "have",
                                            text, part, hi - lo + 1, kMaxSweepRuns));
  return {lo, hi - lo + 1};
}

}  // namespace

std::vector<std::uint64_t> parse_seeds(const std::string& text) {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> items;
  std::uint64_t total = 0;
  for (std::size_t start = 0;;) {
    const std::size_t comma = text.find(',', start);
    items.push_back(seed_item(text, text.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    total += items.back().second;
    if (total > kMaxSweepRuns)
      throw std::invalid_argument(
          fmt::format("--seeds {}: more than {} seeds, the most runs a sweep may have", text, kMaxSweepRuns));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  std::vector<std::uint64_t> out;
  out.reserve(total);
  for (const auto& [first, count] : items)
    for (std::uint64_t i = 0; i < count; ++i) out.push_back(first + i);
  // A seed listed twice would be the same run, written twice to one log.
  std::set<std::uint64_t> seen;
  for (const auto s : out)
    if (!seen.insert(s).second) throw std::invalid_argument(fmt::format("--seeds {}: seed {} is listed twice", text, s));
  return out;
}

std::vector<SweepRun> plan_sweep(const SweepOptions& o) {
  if (o.configs.empty()) throw std::invalid_argument("sweep: at least one --config is needed");
  const std::vector<std::uint64_t> seeds = parse_seeds(o.seeds);
  const std::vector<std::string> variants = o.variants.empty() ? std::vector<std::string>{""} : o.variants;
  for (std::size_t a = 0; a < o.variants.size(); ++a)
    for (std::size_t b = a + 1; b < o.variants.size(); ++b)
      if (o.variants[a] == o.variants[b])
        throw std::invalid_argument(fmt::format("--variants: '{}' is listed twice", o.variants[a]));
  const std::uint64_t n = static_cast<std::uint64_t>(o.configs.size()) * variants.size() * seeds.size();
  if (n > kMaxSweepRuns)
    throw std::invalid_argument(fmt::format("sweep: {} configs x {} variants x {} seeds = {} runs, more than the {} a "
                                            "sweep may have; split it into several sweeps",
                                            o.configs.size(), variants.size(), seeds.size(), n, kMaxSweepRuns));
  std::vector<SweepRun> runs;
  runs.reserve(n);
  for (const auto& c : o.configs)
    for (const auto& v : variants)
      for (const auto s : seeds)
        runs.push_back({c, v, s,
                        o.out_dir / fmt::format("{}{}-seed{}.h5", c.stem().string(), v.empty() ? "" : "-" + v, s)});
  // Logs are named after the config's file name: two configs of the same name would share logs.
  std::map<std::filesystem::path, const SweepRun*> by_out;
  for (const SweepRun& r : runs) {
    const auto [it, fresh] = by_out.emplace(r.out, &r);
    if (!fresh)
      throw std::invalid_argument(fmt::format("sweep: {} and {} would both write {}; rename one of the configs",
                                              it->second->config.string(), r.config.string(), r.out.string()));
  }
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
  t.command_line = o.command_line;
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
