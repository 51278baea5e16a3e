// Opening a run's log: a new one, or the log of a resumed run checked and cut back to its
// checkpoint. Every check runs before the file is opened for writing.
#include <fmt/format.h>

#include <stdexcept>

#include "run_setup.hpp"

namespace spsarl::run::detail {

ResumeLogState check_resume_log(const std::filesystem::path& out, const ResumeSource& resume,
                                std::int64_t total_iterations) {
  const io::Checkpoint& c = resume.checkpoint;
  if (!std::filesystem::exists(out))
    throw std::runtime_error(fmt::format("cannot resume: the run log {} does not exist", out.string()));
  const io::RunContents existing = io::read_run(out);
  if (existing.info.name != c.name)
    throw std::runtime_error(fmt::format("cannot resume: {} is the log of run '{}', the checkpoint is of '{}'",
                                         out.string(), existing.info.name, c.name));
  if (existing.info.config_hash != c.config_hash)
    throw std::runtime_error(fmt::format(
        "cannot resume: {} was written with config {} but checkpoint {} with config {} (a log of another run "
        "with the same name?)",
        out.string(), existing.info.config_hash, resume.path.string(), c.config_hash));
  ResumeLogState st;
  st.rows_found = static_cast<std::int64_t>(existing.rows.size());
  if (st.rows_found < c.next_iteration)
    throw std::runtime_error(fmt::format("cannot resume: {} has {} iteration rows, checkpoint {} needs {}",
                                         out.string(), st.rows_found, resume.path.string(), c.next_iteration));
  if (c.next_iteration > 0) st.wall_time_offset = existing.rows[static_cast<std::size_t>(c.next_iteration - 1)].wall_time;
  st.completed = existing.status == "completed" && c.next_iteration >= total_iterations &&
                 st.rows_found == c.next_iteration && existing.theta_final.has_value();
  st.prior_wire = WireTotals::from_log(existing);
  return st;
}

io::RunLog reopen_run_log(const std::filesystem::path& out, const io::RunInfo& info, const ResumeSource& resume,
                          const std::vector<std::string>& forced_changes) {
  const io::Checkpoint& c = resume.checkpoint;
  // All checks passed: from here on the copy is modified, and the log only when it is published.
  io::RunLog log = io::RunLog::open_resume_copy(out, info);
  log.truncate(c.next_iteration);
  if (!forced_changes.empty()) log.set_attribute("resume_forced_config_changes", join(forced_changes, "; "));
  log.set_status("running", fmt::format("resumed at iteration {} from {}", c.next_iteration, resume.path.string()),
                 c.next_iteration);
  return log;
}

io::RunLog create_run_log(const TrainOptions& o, const std::filesystem::path& checkpoint, const io::RunInfo& info) {
  // A checkpoint already at our path belongs to an earlier run; keep it unless told.
  if (std::filesystem::exists(checkpoint) && !o.overwrite)
    throw std::runtime_error(fmt::format("checkpoint {} exists; pass --resume to continue that run or "
                                         "--overwrite to start over",
                                         checkpoint.string()));
  io::RunLog log = io::RunLog::open(o.out, info, o.overwrite ? io::OpenMode::kOverwrite : io::OpenMode::kCreate);
  if (o.overwrite) {
    std::error_code ec;
    std::filesystem::remove(checkpoint, ec);
    std::filesystem::remove(io::checkpoint_sibling(checkpoint, ".prev"), ec);
  }
  log.set_status("running", "", 0);
  return log;
}

}  // namespace spsarl::run::detail
