// `spsarl sweep`: runs handed to rank groups as they come free; each run is a `spsarl train`.
#include "spsarl/app/sweep_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "spsarl/app/train_command.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/dist/mpi_session.hpp"
#include "spsarl/io/run_log.hpp"

namespace spsarl::app {
namespace {

// What the group root decides about one run before the group trains it.
enum class Plan : std::uint64_t {
  kRun = 0,
  kSkip = 1,      ///< its log is a completed run of exactly this config: not run again
  kResume = 2,    ///< --resume and its checkpoint exists: continue from it
  kRestart = 3,   ///< --resume, a log of this run but no checkpoint yet: start it afresh
  kConflict = 4,  ///< a log of something else is in the way (without --overwrite)
  kStop = 5,      ///< SIGINT/SIGTERM arrived: launch nothing more
  kDiverged = 6,  ///< its log is a diverged run of exactly this config: reported, not run again
};

// The log at `out` is compared with the planned run's config hash, so a changed --set, another
// config file of the same name or an edited config is never mistaken for a finished run.
Plan plan_run(const SweepOptions& o, const TrainOptions& t, std::string& why) {
  if (stop_requested()) return Plan::kStop;
  if (o.overwrite) return Plan::kRun;
  std::error_code ec;
  const bool has_log = std::filesystem::exists(t.out, ec);
  const bool has_ckpt = std::filesystem::exists(std::filesystem::path(t.out.string() + ".ckpt"), ec);
  if (!has_log) return o.resume && has_ckpt ? Plan::kResume : Plan::kRun;
  io::RunContents log;
  std::string planned_hash;
  try {
    planned_hash = config::load_config(t.config, config_overrides(t)).hash();
    log = io::read_run(t.out);
  } catch (const std::exception& e) {
    why = e.what();
    return Plan::kConflict;
  }
  if (log.info.config_hash != planned_hash) {
    why = fmt::format("{} holds a run of another config (hash {}, this run's is {}); pass --overwrite or use another --out-dir",
                      t.out.string(), log.info.config_hash, planned_hash);
    return Plan::kConflict;
  }
  if (log.status == "completed") return Plan::kSkip;
  // A diverged run is final too: every draw is keyed, so running it again diverges again.
  if (log.status == "diverged") return Plan::kDiverged;
  if (o.resume) return has_ckpt ? Plan::kResume : Plan::kRestart;
  why = fmt::format("{} is an unfinished run ({}); pass --resume to continue it", t.out.string(), log.status);
  return Plan::kConflict;
}

}  // namespace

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

int run_sweep(const SweepOptions& o, dist::Communicator* world) {
  const bool root = world == nullptr || world->rank() == 0;
  std::vector<SweepRun> runs;
  std::uint64_t ok = 1;
  try {
    runs = plan_sweep(o);
    if (o.group_size < 1) throw std::invalid_argument("--group-size must be at least 1");
    if (root) std::filesystem::create_directories(o.out_dir);
  } catch (const std::exception& e) {
    if (root) fmt::print(stderr, "spsarl sweep: error: {}\n", e.what());
    ok = 0;
  }
  // Every rank learns whether the root could set up, so none waits for a root that gave up.
  if (world != nullptr) world->broadcast(&ok, sizeof ok, 0);
  if (ok == 0) return kExitError;

  std::optional<dist::Communicator> group_comm;
  std::optional<dist::RunDispenser> dispenser;
  if (world != nullptr) {
    world->barrier();  // the output directory exists before any group writes to it
    group_comm.emplace(world->split_groups(std::min(o.group_size, world->size())));
    dispenser.emplace(*world);
  }
  const bool group_root = !group_comm || group_comm->rank() == 0;
  int worst = kExitOk;
  for (std::int64_t next = 0;;) {
    // Dynamic assignment: a group that finishes takes the next run. Each run's result does not
    // depend on which group trains it, only the order in which logs appear does.
    std::int64_t i = dispenser ? (group_root ? dispenser->next() : 0) : next++;
    if (group_comm) group_comm->broadcast(&i, sizeof i, 0);
    if (i >= static_cast<std::int64_t>(runs.size())) break;
    const SweepRun& r = runs[static_cast<std::size_t>(i)];
    TrainOptions t;
    t.config = r.config;
    t.sets = o.sets;
    if (!r.variant.empty()) t.variant = r.variant;
    t.seed = r.seed;
    t.out = r.out;
    t.overwrite = o.overwrite;
    t.quiet = true;
    // The group root decides and tells its group, so no rank reads a file another is writing.
    std::string why;
    auto plan = static_cast<std::uint64_t>(group_root ? plan_run(o, t, why) : Plan::kRun);
    if (group_comm) group_comm->broadcast(&plan, sizeof plan, 0);
    const auto name = r.out.filename().string();
    switch (static_cast<Plan>(plan)) {
      case Plan::kStop:
        break;
      case Plan::kSkip:
        if (group_root && !o.quiet) fmt::print("sweep: run {}/{} {} -> already completed\n", i + 1, runs.size(), name);
        continue;
      case Plan::kDiverged:
        if (group_root && !o.quiet) fmt::print("sweep: run {}/{} {} -> diverged earlier (see its log)\n", i + 1, runs.size(), name);
        worst = std::max(worst, kExitDiverged);
        continue;
      case Plan::kConflict:
        if (group_root) fmt::print(stderr, "sweep: run {}/{} {} -> not run: {}\n", i + 1, runs.size(), name, why);
        worst = std::max(worst, kExitError);
        continue;
      case Plan::kResume:
        t.resume = true;
        break;
      case Plan::kRestart:
        // Killed before its first checkpoint: nothing to resume from, so the run starts over.
        if (group_root && !o.quiet)
          fmt::print("sweep: run {}/{} {} -> no checkpoint yet, starting it again\n", i + 1, runs.size(), name);
        t.overwrite = true;
        break;
      case Plan::kRun:
        break;
    }
    if (static_cast<Plan>(plan) == Plan::kStop) break;
    const int rc = run_train(t, group_comm ? &*group_comm : nullptr);
    if (group_root && !o.quiet)
      fmt::print("sweep: run {}/{} {} -> {} (exit {})\n", i + 1, runs.size(), r.out.filename().string(),
                 rc == kExitOk ? "done" : "FAILED", rc);
    worst = std::max(worst, rc);
    if (rc == kExitInterrupted) break;  // SIGINT/SIGTERM stops the sweep, not just one run
  }
  if (world != nullptr) {
    // One exit code for the whole job: the worst of any run on any rank.
    const auto all = world->allgather(static_cast<std::uint64_t>(worst));
    for (auto v : all) worst = std::max(worst, static_cast<int>(v));
  }
  return worst;
}

}  // namespace spsarl::app
