// Logs of sweeps from before the naming rule "file stem = run name" (they were named
// `<config stem>[-<variant>]-seed<k>.h5`) are renamed to the run's name, with their
// checkpoints, so `sweep --resume` continues them and a directory never holds one run twice.
#include <fmt/format.h>

#include <set>
#include <stdexcept>

#include "spsarl/io/checkpoint.hpp"
#include "spsarl/io/run_log.hpp"
#include "sweep_internal.hpp"

namespace spsarl::run::detail {
namespace {

bool present(const std::filesystem::path& p) {
  std::error_code ec;
  return std::filesystem::exists(p, ec);
}

// The log, its checkpoint and the previous checkpoint, in the order they are renamed: the log
// last, so a failure part-way leaves the old name with its log and the new one without.
std::vector<std::filesystem::path> run_files(const std::filesystem::path& log) {
  return {io::checkpoint_sibling(log, ".ckpt.prev"), io::checkpoint_sibling(log, ".ckpt"), log};
}

// Only a log that holds this very run is renamed; anything else keeps its name and is left alone.
bool holds_run(const std::filesystem::path& log, const std::string& name) {
  try {
    return io::read_run(log).info.name == name;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::vector<std::string> migrate_legacy_logs(const SweepOptions& o,
                                             const std::vector<SweepRun>& runs) {
  std::set<std::filesystem::path> planned;
  for (const SweepRun& r : runs) planned.insert(r.out);
  std::vector<std::string> renamed;
  for (const SweepRun& r : runs) {
    if (!r.grid.empty()) continue;  // grids came with the new rule
    const std::filesystem::path old = legacy_log_path(o, r);
    if (old == r.out || planned.count(old) != 0 || !present(old) || present(r.out) ||
        present(io::checkpoint_sibling(r.out, ".ckpt")) || !holds_run(old, r.name))
      continue;
    const auto from = run_files(old), to = run_files(r.out);
    for (std::size_t i = 0; i < from.size(); ++i) {
      if (!present(from[i])) continue;
      std::error_code ec;
      std::filesystem::rename(from[i], to[i], ec);
      if (ec)
        throw std::runtime_error(
            fmt::format("cannot rename {} to {} (the log file name is now the run name): {}",
                        from[i].string(), to[i].string(), ec.message()));
    }
    renamed.push_back(fmt::format("{} -> {}", old.filename().string(), r.out.filename().string()));
  }
  return renamed;
}

}  // namespace spsarl::run::detail
