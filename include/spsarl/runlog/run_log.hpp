// The HDF5 run log: one file per training run, written as the run goes (RunLog) and read back
// by tests and tools (read_run). HDF5 itself stays behind the pimpl in src/runlog/: nothing in
// this header needs the HDF5 headers.
//
// clang-format off
// ## Run log schema, version 2 (version 1 logs are read too: they lack the provenance,
// sessions/, config_resolved_toml and units/description, and stored counts as float64)
//
// One HDF5 file holds exactly one run. Strings are variable-length UTF-8, integers
// little-endian, reals IEEE float64. `<name>` is RunInfo::name, e.g. `acrobot_stochastic-all-seed3`.
// Every dataset has string attributes `units` and `description`. The full reference is
// experiments/analysis/LOG_SCHEMA.md.
//
// | path | kind | type | content |
// | --- | --- | --- | --- |
// | `/` @`spsarl_schema_version` | attribute | int64 | `2` |
// | `/` @`spsarl_version` | attribute | string | version of the spsarl that created the file |
// | `/runs/<name>` | group | | the run (exactly one per file) |
// | `/runs/<name>` @`name`, @`config_toml`, @`config_resolved_toml`, @`config_hash`, @`spsarl_version`, @`method`, @`variant` | attributes | string | RunInfo fields; `variant` may be empty |
// | `/runs/<name>` @`seed` | attribute | uint64 | RunInfo::seed |
// | `/runs/<name>` @`spsarl_git_commit`, @`spsarl_git_describe`, @`build_type`, @`compiler`, @`command_line`, @`host`, @`start_time_utc` | attributes | string | RunInfo::session: the creating session's provenance |
// | `/runs/<name>` @`ranks` | attribute | int64 | processes of the creating session |
// | `/runs/<name>/sessions/<field>` | datasets [sessions] | string, int64 (`ranks`, `first_iteration`) | one entry per session (SessionInfo), appended by add_session |
// | `/runs/<name>` @`status` | attribute | string | `running` at creation, then `completed`, `diverged`, `failed` or `interrupted` |
// | `/runs/<name>` @`status_message` | attribute | string | free text, empty at creation |
// | `/runs/<name>` @`status_iteration` | attribute | int64 | iteration the status refers to, `-1` at creation |
// | `/runs/<name>` @*other* | attribute | string, int64 or float64 | extras from `set_attribute` (e.g. wire byte counts) |
// | `/runs/<name>/config` @*key* | attributes | string | one per resolved config key, creation order tracked |
// | `/runs/<name>/theta_layout/names` | dataset [B] | string | block names in θ order (`W_s`, `W_h`, `W_a`) |
// | `/runs/<name>/theta_layout/offsets` | dataset [B] | int64 | first index of each block in θ |
// | `/runs/<name>/theta_layout/rows`, `.../cols` | dataset [B] | int64 | block shape; blocks are column-major |
// | `/runs/<name>/theta_initial` | dataset [n] | float64 | θ before the first iteration |
// | `/runs/<name>/theta_final` | dataset [n] | float64 | θ at the end; absent until written |
// | `/runs/<name>/theta_best` | dataset [n] or [0] | float64 | θ_best (io::BestTheta), [0] while none; absent in logs of an spsarl before it |
// | `/runs/<name>/theta_best` @`best_iteration`, @`first_iteration`, @`next_iteration` | attributes | int64 | BestTheta's iteration (-1 = none), first_iteration, next_iteration |
// | `/runs/<name>/theta_best` @`best_eval_return` | attribute | float64 | BestTheta::eval_return |
// | `/runs/<name>/theta_best_observation_stats` | dataset [1 + 2d] | float64 | BestTheta::observation_stats, with observation normalisation only |
// | `/runs/<name>/iterations/<field>` | dataset [rows], max unlimited, chunks of 256 | see below | one row per iteration |
// | `/runs/<name>/<vector>` | dataset [m] | float64 or int64 | extras from `write_vector` (e.g. per-rank byte counts) |
//
// Iteration fields (all the same length):
//
// | field | type | meaning |
// | --- | --- | --- |
// | `iteration` | int64 | iteration index k |
// | `l_k` | float64 | step size (gain) of iteration k |
// | `c_k` | float64 | perturbation size of iteration k |
// | `f_plus`, `f_minus` | float64 | F(θ ± c_k Δ), mean over directions and episodes |
// | `eval_return` | float64 | evaluation return |
// | `eval_steps` | int64 | environment steps of the evaluation |
// | `episode_steps` | int64 | all environment steps of the iteration |
// | `wall_time` | float64 | seconds since run start |
// | `active_block` | int32 | index of the block perturbed, `-1` = all |
// | `gradient_norm` | float64 | norm of the gradient estimate |
//
// ### Crash safety
//
// Files use HDF5's default (earliest) file format, and the writer's metadata cache never evicts,
// so HDF5 writes metadata only inside flush() and close(). After a kill -9 the file holds the
// state of the last completed flush(): read_run and plain `h5py.File(p, "r")` open it (no SWMR
// flag, no h5clear), and rows appended after that flush are lost. Measured (/tmp on local disk,
// shared 2-core machine): append ≈ 20 µs/row; append + flush ≈ 60-100 µs/row for the first few
// thousand rows, rising to ≈ 120-240 µs/row at 20k-100k rows (the same with HDF5's default
// cache: the growth is HDF5's, not the disabled eviction's; peak RSS 25 MB at 100k rows).
// SWMR (libver latest + H5F_ACC_SWMR_WRITE) was rejected: a SWMR file whose writer died stays
// marked "open for write", and plain h5py refuses to open it until `h5clear -s`; SWMR writers
// also may not add attributes or datasets (status, theta_final). Not covered: power loss
// (flush() does not fsync) and a kill in the middle of flush() itself. A full disk is covered:
// every write is made inside disk space claimed before it (src/runlog/space_reservation.hpp),
// and a claim that fails ends the log's writing (even its close's) with the file as of its
// last flush. While a writer has the
// file open, HDF5 1.10 holds a file lock: a live reader needs HDF5_USE_FILE_LOCKING=FALSE.
// clang-format on
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "spsarl/core/best_theta.hpp"
#include "spsarl/core/iteration_stats.hpp"
#include "spsarl/core/run_identity.hpp"
#include "spsarl/optim/blocks.hpp"

namespace spsarl::io {

namespace detail {
struct RunLogImpl;  // HDF5 handles; defined in src/runlog/run_log.cpp
}  // namespace detail

/// The provenance of one session of a run (its creation, or a resume): what build ran it, how,
/// where and when. Written as /runs/<name>/sessions/ entries; the creating session's also as
/// run attributes.
struct SessionInfo {
  std::string spsarl_version;
  std::string git_commit;    ///< BuildInfo::git_commit
  std::string git_describe;  ///< BuildInfo::git_describe
  std::string build_type;
  std::string compiler;
  std::string command_line;    ///< argv, shell-quoted and joined by spaces
  std::string host;            ///< host name of the writing process
  std::string start_time_utc;  ///< ISO 8601, e.g. 2026-12-16T09:55:42Z
  std::int64_t ranks = 1;      ///< processes of the session (1 = serial)
  std::int64_t first_iteration = 0;
};

/// Everything known about a run before its first iteration; written once as attributes and
/// datasets of /runs/<name>. The identity's config_overrides are not stored in the log.
struct RunInfo : RunIdentity {
  /// Config::resolved_toml(): every value in force as config text, written as the run's
  /// `config_resolved_toml` attribute. Empty when read from a log written before it existed.
  std::string config_resolved_toml;
  SessionInfo session;        ///< the creating session (read back: empty fields and ranks 0 in a v1 log)
  optim::BlockLayout layout;  ///< written as parallel datasets under /runs/<name>/theta_layout
  Eigen::VectorXd theta_initial;
};

enum class OpenMode {
  kCreate,     ///< create a new file; fail if the file exists (the existing file is not touched)
  kOverwrite,  ///< create a new file beside an existing one, then rename it over the old one
  kResume,     ///< open an existing log; it must hold the run named in RunInfo::name
};

/// Any run log failure; the message names the file and what failed.
class RunLogError : public std::runtime_error {
 public:
  RunLogError(const std::filesystem::path& path, const std::string& what);
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

/// OpenMode::kCreate found an existing file.
class RunLogExistsError : public RunLogError {
  using RunLogError::RunLogError;
};

/// The file is not an HDF5 file, is damaged, or is not an spsarl run log of a known schema.
class RunLogFormatError : public RunLogError {
  using RunLogError::RunLogError;
};

/// Another process has the file open (HDF5's file lock): nothing was changed.
class RunLogBusyError : public RunLogError {
  using RunLogError::RunLogError;
};

/// OpenMode::kResume found a log of another run.
class RunLogMismatchError : public RunLogError {
  using RunLogError::RunLogError;
};

/// What the existing file `path` is if it is not something `--overwrite` may replace with a run
/// log: "" for an spsarl run log (readable or not by this build, or damaged: cut short by a full
/// disk) and for an empty file (a run killed before writing its first byte); otherwise a phrase such as "an spsarl
/// evaluation file", "an spsarl checkpoint" or "a text file". Throws RunLogBusyError if another process has it open.
[[nodiscard]] std::string describe_non_run_log(const std::filesystem::path& path);

/// The writer of one run's log. Move-only; the destructor closes the file (and swallows errors:
/// call close() to see them).
class RunLog {
 public:
  /// Opens or creates the log at `path`. kCreate and kOverwrite write `info` and flush, so the
  /// new file is complete before the first iteration; kResume ignores all of `info` but its name.
  /// kOverwrite and kResume refuse (RunLogBusyError) a file that another process has open.
  /// kOverwrite builds the new log as `<path>.new.<pid>` while it holds the old file's lock and
  /// renames it over `path` only once it is complete: until then the old log is untouched, and
  /// a process still reading the old file keeps its own copy. kOverwrite replaces only an
  /// spsarl run log (or an empty file): anything else is refused, naming what it is
  /// (describe_non_run_log).
  static RunLog open(const std::filesystem::path& path, const RunInfo& info, OpenMode mode);
  /// What `train --resume` opens: the log at `path` is copied to `<path>.new.<pid>` (mode and,
  /// where allowed, owner kept; fsynced) and the copy is opened as kResume opens a log. Every
  /// change goes to the copy until publish() renames it over `path`; a RunLog destroyed (or
  /// closed) before that removes the copy, and `path` stays byte-identical. Refused before
  /// anything is written when the file system has less free space than the log's size. The
  /// original's HDF5 lock is held until publish(). A symbolic link at `path` is followed: its
  /// target is replaced, the link stays.
  static RunLog open_resume_copy(const std::filesystem::path& path, const RunInfo& info);

  RunLog(RunLog&&) noexcept;
  RunLog& operator=(RunLog&&) noexcept;
  ~RunLog();

  /// Extends every iteration dataset by one row. Not durable until flush().
  void append(const IterationStats& r);
  /// Writes everything to the file (H5Fflush); what is flushed survives kill -9 of this process.
  /// The disk space the flush writes into is claimed first: a full disk (or quota, or `ulimit
  /// -f`) fails the claim, and from then on nothing more is written to the file, not even by
  /// the destructor: it keeps its last flush, which a resume continues from.
  void flush();
  /// Number of iteration rows.
  [[nodiscard]] std::int64_t rows() const;
  /// Drops rows >= n_rows (for resume from a checkpoint taken at row n_rows), then flushes.
  void truncate(std::int64_t n_rows);
  /// Sets attributes status, status_message, status_iteration, then flushes. `status` must be
  /// one of "running", "completed", "diverged", "failed", "interrupted".
  void set_status(std::string_view status, std::string_view message, std::int64_t iteration);
  /// Writes /runs/<name>/theta_final, replacing an earlier one.
  void write_theta_final(const Eigen::VectorXd& theta);
  /// Writes θ_best (/runs/<name>/theta_best and its attributes), then flushes. With
  /// `theta_changed` false only the attributes are rewritten: θ_best's values must be the ones
  /// written last. Crash-safe: a kill while the values are rewritten leaves best_iteration -1.
  void write_theta_best(const BestTheta& best, bool theta_changed = true);
  /// Extra run attribute (string); replaces an attribute of the same name. Names used by the
  /// schema (name, seed, status, ...) are refused.
  void set_attribute(std::string_view key, std::string_view value);
  /// Extra run attribute (float64); replaces an attribute of the same name.
  void set_attribute(std::string_view key, double value);
  /// Extra run attribute (int64, for counts); replaces an attribute of the same name.
  void set_attribute(std::string_view key, std::int64_t value);
  /// A 1-D float64 dataset /runs/<name>/<name> (replaced if present), with its `units` and
  /// `description` attributes. Names used by the schema (iterations, config, theta_*, sessions)
  /// and names containing '/' are refused.
  void write_vector(std::string_view name, const std::vector<double>& v, std::string_view units,
                    std::string_view description);
  /// The same as an int64 dataset (counts).
  void write_vector(std::string_view name, const std::vector<std::int64_t>& v, std::string_view units,
                    std::string_view description);
  /// Appends a session (a resume) to /runs/<name>/sessions; the run attributes keep the
  /// creating session's provenance.
  void add_session(const SessionInfo& session);
  /// open_resume_copy's log: flushes and fsyncs the copy, renames it over the original (atomic)
  /// and fsyncs the directory; from then on the log is the original's path, as in any other mode
  /// (path() says so). Does nothing for a log opened otherwise.
  void publish();
  /// Flushes and closes the file, throwing on failure; afterwards only path() may be called.
  void close();
  [[nodiscard]] const std::filesystem::path& path() const;
  /// The most a log flushed every `rows_per_flush` rows claims past the end of what it has
  /// allocated: the new chunks of every iteration dataset with the growth of their chunk index,
  /// and HDF5's allocation blocks. A file size limit must leave this much room past the log's
  /// size for its next flush.
  [[nodiscard]] static std::uint64_t claim_margin(std::int64_t rows_per_flush) noexcept;
  /// A diagnostic for tests: the most bytes any write so far reached past the disk space claimed
  /// for it (0 unless the claims' bound is wrong, or the filesystem cannot claim).
  [[nodiscard]] std::uint64_t unclaimed_bytes() const;

 private:
  explicit RunLog(std::unique_ptr<detail::RunLogImpl> impl);
  // `claimed`: `create_at` is an empty file the caller just created for this (truncated, not
  // refused). On failure nothing is left at `create_at`.
  static RunLog create_new(const std::filesystem::path& path, const std::filesystem::path& create_at,
                           const RunInfo& info, bool claimed);
  static RunLog create_replacing(const std::filesystem::path& path, const RunInfo& info);
  std::unique_ptr<detail::RunLogImpl> impl_;
};

/// A run read back by read_run.
struct RunContents {
  RunInfo info;
  std::vector<IterationStats> rows;
  std::optional<Eigen::VectorXd> theta_final;
  std::optional<BestTheta> theta_best;  ///< absent in a log written before spsarl tracked θ_best
  std::string status;
  std::string status_message;
  std::int64_t status_iteration = -1;
  std::map<std::string, std::string> text_attributes;      ///< set_attribute(key, string)
  std::map<std::string, double> number_attributes;         ///< set_attribute(key, double or int64)
  std::map<std::string, std::int64_t> integer_attributes;  ///< the int64 ones of those, exactly
  std::map<std::string, std::vector<double>> vectors;      ///< write_vector (int64 ones converted)
  std::vector<SessionInfo> sessions;                       ///< sessions/, in order (empty in a v1 log)
};

/// Reads the single run of the log at `path` (there is exactly one /runs/<name> per file).
/// If the iteration datasets differ in length (a damaged file), the common prefix is returned.
RunContents read_run(const std::filesystem::path& path);

/// The identity and config of the single run of the log at `path` (RunInfo without layout and
/// θ): what rebuilding its config needs, without reading the iteration rows.
RunInfo read_run_info(const std::filesystem::path& path);

/// Whether `path` starts with the HDF5 signature, at offset 0 or at 512, 1024, 2048, ... (after
/// a user block), as HDF5 itself looks for it. Reads only those bytes; false if unreadable.
bool has_hdf5_signature(const std::filesystem::path& path);

}  // namespace spsarl::io
