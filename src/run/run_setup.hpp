// The checks and set-up steps of a run session (private to src/run): each one reads and
// verifies, none of them modifies anything on disk except open_run_log, the last step.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "spsarl/checkpoint/checkpoint.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/run/options.hpp"
#include "spsarl/run/run_session.hpp"
#include "spsarl/runlog/run_log.hpp"
#include "spsarl/train/algorithm.hpp"
#include "wire_totals.hpp"

namespace spsarl::run::detail {

/// A resume's checkpoint, with its path.
struct ResumeSource {
  std::filesystem::path path;
  io::Checkpoint checkpoint;
};

/// Reads the checkpoint to resume from; a damaged one names the kept `.prev` if there is one.
ResumeSource load_resume_source(const std::filesystem::path& path);

/// The run's config: --config with the overrides, or else the checkpoint's own config (its text
/// and recorded overrides, then these).
/// `names` say where each override came from (config_override_names), for messages.
config::Config resolve_config(const TrainOptions& o, const std::vector<std::string>& overrides,
                              const std::vector<std::string>& names, const std::optional<ResumeSource>& resume);

/// Refuses outputs that are devices or directories, missing directories, and a checkpoint path
/// that would land on the log.
void check_output_paths(const std::filesystem::path& out, const std::filesystem::path& checkpoint);

/// "<task>-<variant>-seed<k>" for SPSA, "<task>-<method>-seed<k>" for a baseline;
/// "<task>-<variant>-<tag>-seed<k>" with a tag (TrainOptions::tag).
std::string run_name(const config::Config& c, const std::string& tag = {});

/// The identity every checkpoint and the log of this run record.
io::RunIdentity make_identity(const config::Config& c, const std::string& tag = {});

/// Checks that `resume` is a checkpoint of this run and fits the config; adopts its config hash
/// into `identity`; restores `algorithm`. Returns the config changes --force accepted.
std::vector<std::string> apply_resume(const ResumeSource& resume, bool force, io::RunIdentity& identity,
                                      train::Algorithm& algorithm);

/// The θ_best a resumed run continues from, moved out of the checkpoint after checks against it
/// and the run's `dim` parameters. A checkpoint written before spsarl tracked θ_best (format 1
/// or 2) gives none yet, tracked from its next iteration on (BestTheta::first_iteration).
io::BestTheta resume_best(ResumeSource& resume, Eigen::Index dim);

/// What the log of a resumed run holds, checked against the checkpoint (read only).
struct ResumeLogState {
  double wall_time_offset = 0.0;  ///< wall_time of the checkpoint's last row
  std::int64_t rows_found = 0;
  bool completed = false;  ///< a completed run whose log and checkpoint both end at its last iteration
  WireTotals prior_wire;   ///< the MPI figures of the earlier sessions
};
ResumeLogState check_resume_log(const std::filesystem::path& out, const ResumeSource& resume,
                                std::int64_t total_iterations);
/// Opens a copy of the checked log of a resumed run (io::RunLog::open_resume_copy) and cuts it
/// back to the checkpoint; the caller makes the resume's other changes and publishes it.
io::RunLog reopen_run_log(const std::filesystem::path& out, const io::RunInfo& info, const ResumeSource& resume,
                          const std::vector<std::string>& forced_changes);
/// The log of a new run (and, with --overwrite, the old run's checkpoints removed).
io::RunLog create_run_log(const TrainOptions& o, const std::filesystem::path& checkpoint, const io::RunInfo& info);

std::string join(const std::vector<std::string>& v, const char* sep);

/// Refuses a path with a component longer than NAME_MAX or a length of PATH_MAX or more; `what`
/// names the option it came from.
void check_path_length(const std::filesystem::path& p, const std::string& what);
/// The log's and the checkpoint's paths (with the checkpoint's `.tmp` and `.prev`), before
/// training starts rather than at the first checkpoint.
void check_output_path_lengths(const std::filesystem::path& out, const std::filesystem::path& checkpoint,
                               const std::string& what = "--out");

}  // namespace spsarl::run::detail
