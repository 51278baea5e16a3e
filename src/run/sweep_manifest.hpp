// The sweep manifest, `<out-dir>/manifest.json` (private to src/run): the planned runs and the
// status of each, replaced atomically (temporary file + rename) under a POSIX record lock on
// `manifest.json.lock`, so the root of every rank group can update its own runs' entries.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "spsarl/run/sweep.hpp"

namespace spsarl::run::detail {

inline constexpr const char* kManifestName = "manifest.json";

/// FNV-1a over each run's name, log file name, config hash and seed, in order: two sweeps plan
/// the same runs exactly when their plan hashes agree.
std::string plan_hash(const std::vector<SweepRun>& runs);

/// Read only, before anything is written: why the manifest in --out-dir forbids this sweep
/// (it plans other runs, or cannot be read), or nothing.
std::optional<std::string> manifest_problem(const SweepOptions& o,
                                            const std::vector<SweepRun>& runs);

/// The sweep's root, once the plan is accepted: writes a manifest of planned runs, or keeps the
/// statuses of an existing one of the same plan (runs it left "running" become "interrupted":
/// the job that ran them is gone; returns how many). --overwrite starts every run as "planned"
/// again.
std::size_t open_manifest(const SweepOptions& o, const std::vector<SweepRun>& runs, int ranks);

/// One run's new status (planned, running, completed, diverged, failed, interrupted), with a
/// message and the run's exit code (nothing: not finished). Called by a group root; throws
/// std::runtime_error if the manifest cannot be read or replaced.
void update_manifest(const std::filesystem::path& out_dir, std::size_t index,
                     const std::string& status, const std::string& message,
                     std::optional<int> exit_code);

}  // namespace spsarl::run::detail
