// `spsarl sweep`: runs handed to rank groups as they come free; each run is a `spsarl train`.
#include "spsarl/app/sweep_command.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "spsarl/app/train_command.hpp"
#include "spsarl/dist/mpi_session.hpp"
#include "spsarl/io/run_log.hpp"

namespace spsarl::app {
namespace {

// A run whose log says "completed" is not run again (so an interrupted sweep can be re-launched);
// --overwrite runs everything afresh.
bool already_completed(const std::filesystem::path& out) {
  std::error_code ec;
  if (!std::filesystem::exists(out, ec)) return false;
  try {
    return io::read_run(out).status == "completed";
  } catch (const std::exception&) {
    return false;  // unreadable: let `train` report it
  }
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
  return runs;
}

int run_sweep(const SweepOptions& o, dist::Communicator* world) {
  const bool root = world == nullptr || world->rank() == 0;
  std::vector<SweepRun> runs;
  try {
    runs = plan_sweep(o);
    if (o.group_size < 1) throw std::invalid_argument("--group-size must be at least 1");
    if (root) std::filesystem::create_directories(o.out_dir);
  } catch (const std::exception& e) {
    if (root) fmt::print(stderr, "spsarl sweep: error: {}\n", e.what());
    return kExitError;
  }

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
    std::uint64_t skip = (!o.overwrite && group_root && already_completed(r.out)) ? 1 : 0;
    if (group_comm) group_comm->broadcast(&skip, sizeof skip, 0);
    if (skip == 1) {
      if (group_root && !o.quiet)
        fmt::print("sweep: run {}/{} {} -> already completed\n", i + 1, runs.size(), r.out.filename().string());
      continue;
    }
    // With --resume, a run interrupted earlier (its checkpoint exists) continues from it.
    std::error_code ec;
    t.resume = o.resume && std::filesystem::exists(std::filesystem::path(r.out.string() + ".ckpt"), ec);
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
