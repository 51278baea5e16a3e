// A sweep's plan: the seed list, the runs in order, and the decision for one run's log.
#include <fmt/format.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <utility>

#include "spsarl/checkpoint/checkpoint.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/run/signals.hpp"
#include "spsarl/run/sweep.hpp"
#include "spsarl/runlog/run_log.hpp"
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
    throw std::invalid_argument(
        fmt::format("--seeds {}: the range {} has {} seeds, more than the {} runs a sweep may "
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
    items.push_back(
        seed_item(text, text.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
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
    if (!seen.insert(s).second)
      throw std::invalid_argument(fmt::format("--seeds {}: seed {} is listed twice", text, s));
  return out;
}

namespace {

// Every grid point, the last axis varying fastest (like nested loops in --grid order).
std::vector<GridPoint> grid_points(const std::vector<GridAxis>& axes) {
  std::vector<GridPoint> points(1);
  for (const GridAxis& axis : axes) {
    std::vector<GridPoint> next;
    next.reserve(points.size() * axis.values.size());
    for (const GridPoint& p : points)
      for (const std::string& v : axis.values) {
        next.push_back(p);
        next.back().emplace_back(axis.key, v);
      }
    points = std::move(next);
  }
  return points;
}

// The size of the plan, counted before anything is enumerated (saturating: a product of many
// long lists must not wrap around to a small number).
void check_plan_size(const SweepOptions& o, const std::vector<GridAxis>& axes, std::size_t variants,
                     std::size_t seeds) {
  // Doubles: exact up to 2^53 and never wrapping, so a product of long lists cannot look small.
  double points = 1;
  for (const GridAxis& a : axes) points *= static_cast<double>(a.values.size());
  const double n =
      static_cast<double>(o.configs.size()) * static_cast<double>(variants) * points * static_cast<double>(seeds);
  if (n <= static_cast<double>(kMaxSweepRuns)) return;
  const auto count = [](double x) { return x < 1e15 ? fmt::format("{:.0f}", x) : fmt::format("{:.3g}", x); };
  const std::string grid = axes.empty() ? "" : fmt::format("{} grid points x ", count(points));
  throw std::invalid_argument(
      fmt::format("sweep: {} configs x {} variants x {}{} seeds = {} runs, more than the {} a "
                  "sweep may have; split it into several sweeps",
                  o.configs.size(), variants, grid, seeds, count(n), kMaxSweepRuns));
}

}  // namespace

std::vector<SweepRun> plan_sweep(const SweepOptions& o) {
  if (o.configs.empty()) throw std::invalid_argument("sweep: at least one --config is needed");
  const std::vector<std::uint64_t> seeds = parse_seeds(o.seeds);
  const std::vector<std::string> variants = o.variants.empty() ? std::vector<std::string>{""} : o.variants;
  for (std::size_t a = 0; a < o.variants.size(); ++a)
    for (std::size_t b = a + 1; b < o.variants.size(); ++b)
      if (o.variants[a] == o.variants[b])
        throw std::invalid_argument(fmt::format("--variants: '{}' is listed twice", o.variants[a]));
  const std::vector<GridAxis> axes = parse_grids(o);
  check_plan_size(o, axes, variants.size(), seeds.size());
  const std::vector<GridPoint> points = grid_points(axes);
  std::vector<SweepRun> runs;
  runs.reserve(o.configs.size() * variants.size() * points.size() * seeds.size());
  for (const auto& c : o.configs)
    for (const auto& v : variants)
      for (const GridPoint& p : points)
        for (const auto s : seeds) runs.push_back({c, v, p, s, {}, {}, {}});
  return runs;
}

namespace detail {

TrainOptions train_options(const SweepOptions& o, const SweepRun& r) {
  TrainOptions t;
  t.config = r.config;
  t.sets = o.sets;
  for (const auto& [key, value] : r.grid) t.sets.push_back(key + "=" + value);
  t.tag = grid_tag(r.grid);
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
    why = fmt::format(
        "{} holds a run of another config (hash {}, this run's is {}); pass --overwrite or use another --out-dir",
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
