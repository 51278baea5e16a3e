// RunLog (the writer) and read_run (the reader) of the schema documented in run_log.hpp.
#include "spsarl/runlog/run_log.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <system_error>
#include <variant>
#include <vector>

#include "file_lock.hpp"
#include "hdf5_util.hpp"
#include "space_reservation.hpp"
#include "spsarl/core/temp_file.hpp"
#include "spsarl/version.hpp"
#include "theta_best_dataset.hpp"

namespace spsarl::io {

using detail::check;
using detail::checked;
using detail::fail;
using detail::Handle;

RunLogError::RunLogError(const std::filesystem::path& path, const std::string& what)
    : std::runtime_error("run log " + path.string() + ": " + what), path_(path) {}

namespace {

// Version 2 added the provenance attributes and sessions/, config_resolved_toml, `units` and
// `description` on every dataset, and stores counts as int64 (v1: float64). A v1 log differs
// only in what it lacks and in those dtypes, so it is still read (counts come back as numbers).
constexpr std::int64_t kSchemaVersion = 2;
constexpr std::int64_t kOldestReadableSchema = 1;
constexpr hsize_t kChunkRows = 256;

// One iteration dataset per IterationStats member; the table keeps writer, reader and the
// schema's field list in one place.
using FieldPtr = std::variant<std::int64_t IterationStats::*, double IterationStats::*, std::int32_t IterationStats::*>;
struct Field {
  const char* name;
  FieldPtr member;
  const char* units;  // written as the dataset's `units` and `description` attributes
  const char* description;
};
constexpr std::array<Field, 11> kFields = {{
    {"iteration", &IterationStats::iteration, "1", "iteration index k, from 0"},
    {"l_k", &IterationStats::l_k, "1", "step size l_k of iteration k (baselines: their constant learning rate)"},
    {"c_k", &IterationStats::c_k, "theta units", "perturbation size c_k of iteration k (baselines: 0)"},
    {"f_plus", &IterationStats::f_plus, "return",
     "mean return of theta_k + c_k delta over directions and episodes (baselines: the training episode's return)"},
    {"f_minus", &IterationStats::f_minus, "return",
     "mean return of theta_k - c_k delta over directions and episodes (baselines: NaN)"},
    {"eval_return", &IterationStats::eval_return, "return",
     "mean return of the evaluation episodes of theta_{k+1}: the learning curve"},
    {"eval_steps", &IterationStats::eval_steps, "environment steps", "steps of the evaluation episodes"},
    {"episode_steps", &IterationStats::episode_steps, "environment steps",
     "every environment step of iteration k (perturbed episodes and evaluation)"},
    {"wall_time", &IterationStats::wall_time, "seconds", "time since the run started when the row was complete"},
    {"active_block", &IterationStats::active_block, "1",
     "index into theta_layout of the block perturbed, -1 = all blocks"},
    {"gradient_norm", &IterationStats::gradient_norm, "return per theta unit",
     "2-norm of the gradient estimate (baselines: root sum of squared TD errors, in return units)"},
}};
template <class T>
hid_t native_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_NATIVE_DOUBLE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_NATIVE_INT64;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_NATIVE_INT32;
}
template <class T>
hid_t file_type() {
  if constexpr (std::is_same_v<T, double>) return H5T_IEEE_F64LE;
  if constexpr (std::is_same_v<T, std::int64_t>) return H5T_STD_I64LE;
  if constexpr (std::is_same_v<T, std::int32_t>) return H5T_STD_I32LE;
}
template <class T>
struct MemberType;
template <class T>
struct MemberType<T IterationStats::*> {
  using type = T;
};

// Attribute names of /runs/<name> that the schema owns; set_attribute may not overwrite them.
const std::array<const char*, 19> kRunAttributes = {
    "name", "config_toml", "config_resolved_toml", "config_hash", "spsarl_version", "seed", "method", "variant",
    "status", "status_message", "status_iteration",
    // provenance of the session that created the run (sessions/ lists every session)
    "spsarl_git_commit", "spsarl_git_describe", "build_type", "compiler", "command_line", "host", "start_time_utc",
    "ranks"};
// Link names of /runs/<name> that the schema owns; write_vector may not replace them.
const std::array<const char*, 8> kRunLinks = {"iterations",
                                              "config",
                                              "theta_layout",
                                              "theta_initial",
                                              "theta_final",
                                              "theta_best",
                                              "theta_best_observation_stats",
                                              "sessions"};

// sessions/: one entry per session of the run (creation, then each resume), parallel datasets.
struct SessionText {
  const char* name;
  std::string SessionInfo::*member;
  const char* description;
};
const std::array<SessionText, 8> kSessionText = {{
    {"spsarl_version", &SessionInfo::spsarl_version, "version of the spsarl that ran the session"},
    {"spsarl_git_commit", &SessionInfo::git_commit, "git commit it was built from (rev-parse HEAD), or unknown"},
    {"spsarl_git_describe", &SessionInfo::git_describe, "git describe --always --dirty of that build, or unknown"},
    {"build_type", &SessionInfo::build_type, "CMake build type of that build"},
    {"compiler", &SessionInfo::compiler, "compiler id and version of that build"},
    {"command_line", &SessionInfo::command_line, "the command that ran the session, shell-quoted"},
    {"host", &SessionInfo::host, "host name of the process that wrote the log"},
    {"start_time_utc", &SessionInfo::start_time_utc, "UTC start of the session, ISO 8601"},
}};
struct SessionNumber {
  const char* name;
  std::int64_t SessionInfo::*member;
  const char* units;
  const char* description;
};
const std::array<SessionNumber, 2> kSessionNumbers = {{
    {"ranks", &SessionInfo::ranks, "processes", "processes the session ran on (1 = serial)"},
    {"first_iteration", &SessionInfo::first_iteration, "1", "the first iteration the session ran"},
}};
const std::array<const char*, 5> kStatuses = {"running", "completed", "diverged", "failed", "interrupted"};

template <std::size_t N>
bool contains(const std::array<const char*, N>& names, std::string_view s) {
  return std::any_of(names.begin(), names.end(), [&](const char* n) { return s == n; });
}

/// File access properties shared by writer and reader.
Handle file_access(const std::filesystem::path& path, bool writer) {
  Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), path, "cannot create property list");
  if (writer) {
    // Crash safety (see run_log.hpp): with evictions off, dirty metadata stays in memory until
    // H5Fflush, so a killed writer leaves the file as of its last flush instead of a mix of old
    // and new metadata pages. The metadata of a run log is small (a few kB per 256 rows), so an
    // unbounded cache costs nothing. Evictions may only be disabled with automatic resizing off.
    H5AC_cache_config_t cfg;
    cfg.version = H5AC__CURR_CACHE_CONFIG_VERSION;
    check(H5Pget_mdc_config(fapl.get(), &cfg), path, "cannot read metadata cache config");
    cfg.evictions_enabled = false;
    cfg.incr_mode = H5C_incr__off;
    cfg.flash_incr_mode = H5C_flash_incr__off;
    cfg.decr_mode = H5C_decr__off;
    check(H5Pset_mdc_config(fapl.get(), &cfg), path, "cannot set metadata cache config");
  }
  return fapl;
}

/// Refuses a missing file, and one that cannot be opened as asked because of a read-only mount or
/// its permissions, naming the real cause (H5Fopen would call either one damage).
void require_access(const std::filesystem::path& path, bool writer) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw RunLogError(path, "file does not exist");
  // A read-only mount or a file without write permission makes H5Fopen fail as if the file were
  // damaged; ask the kernel first and name the real cause (nothing has been changed yet).
  if (::access(path.c_str(), writer ? (R_OK | W_OK) : R_OK) != 0) {
    const int e = errno;
    if (e == EROFS)
      throw RunLogError(path,
                        "cannot be written: it is on a read-only file system (EROFS); remount it read-write "
                        "or copy the log and its checkpoint elsewhere; nothing was changed");
    if (e == EACCES)
      throw RunLogError(path, std::string("cannot be ") + (writer ? "opened for writing" : "read") +
                                  ": permission denied (EACCES; see its mode and owner, e.g. chmod u+w); nothing "
                                  "was changed");
  }
}

/// Opens an existing file, mapping "not HDF5 / damaged" to RunLogFormatError.
Handle open_file(const std::filesystem::path& path, bool writer) {
  require_access(path, writer);
  Handle fapl = file_access(path, writer);
  htri_t is_hdf5 = H5Fis_hdf5(path.c_str());
  if (is_hdf5 == 0) {
    H5Eclear2(H5E_DEFAULT);
    throw RunLogFormatError(path, "not an HDF5 file (no HDF5 signature), so not an spsarl run log");
  }
  hid_t id = H5Fopen(path.c_str(), writer ? H5F_ACC_RDWR : H5F_ACC_RDONLY, fapl.get());
  if (id < 0) {
    H5Eclear2(H5E_DEFAULT);
    detail::require_not_open_elsewhere(path);  // a lock held elsewhere, not damage: say so
    if (is_hdf5 < 0) fail(path, "cannot open file");
    fail<RunLogFormatError>(path,
                            "cannot open file: damaged or truncated HDF5 file, or locked by "
                            "another process");
  }
  return Handle(id);
}

/// Checks the file attributes of an spsarl log and returns the name of its single run.
std::string single_run_name(hid_t file, const std::filesystem::path& path) {
  if (!detail::has_attribute(file, "spsarl_schema_version", path) || !detail::has_link(file, "runs", path)) {
    throw RunLogFormatError(path, "not an spsarl run log (no spsarl_schema_version or /runs)");
  }
  std::int64_t version = detail::read_int64_attribute(file, "spsarl_schema_version", path);
  if (version < kOldestReadableSchema || version > kSchemaVersion) {
    throw RunLogFormatError(path, "spsarl run log schema version " + std::to_string(version) +
                                      " is not supported (this build reads versions " +
                                      std::to_string(kOldestReadableSchema) + " to " + std::to_string(kSchemaVersion) +
                                      ")");
  }
  Handle runs = checked(H5Gopen2(file, "runs", H5P_DEFAULT), path, "cannot open /runs");
  std::vector<std::string> names = detail::link_names(runs.get(), path);
  if (names.size() != 1) {
    throw RunLogFormatError(path, "expected exactly one run under /runs, found " + std::to_string(names.size()));
  }
  return names.front();
}

// Rewrites every sessions/ dataset with `all` (a run has a handful of sessions).
void write_sessions(hid_t g, const std::vector<SessionInfo>& all, const std::filesystem::path& path) {
  for (const SessionText& t : kSessionText) {
    std::vector<std::string> column;
    for (const SessionInfo& s : all) column.push_back(s.*t.member);
    detail::write_string_dataset(g, t.name, column, path);
    detail::describe_dataset(g, t.name, "", t.description, path);
  }
  for (const SessionNumber& n : kSessionNumbers) {
    std::vector<std::int64_t> column;
    for (const SessionInfo& s : all) column.push_back(s.*n.member);
    detail::write_fixed_dataset(g, n.name, H5T_NATIVE_INT64, H5T_STD_I64LE, column.data(), column.size(), path);
    detail::describe_dataset(g, n.name, n.units, n.description, path);
  }
}

// Every session sessions/ lists; empty for a log written before sessions existed (v1).
std::vector<SessionInfo> read_sessions(hid_t r, const std::filesystem::path& path) {
  std::vector<SessionInfo> out;
  if (!detail::has_link(r, "sessions", path)) return out;
  Handle g = checked(H5Gopen2(r, "sessions", H5P_DEFAULT), path, "cannot open group sessions");
  std::size_t n = 0;
  bool first = true;
  auto fit = [&](std::size_t len, const char* name) {
    if (!first && len != n) throw RunLogFormatError(path, std::string("sessions/") + name + " differs in length");
    n = len;
    first = false;
    out.resize(n);
  };
  for (const SessionText& t : kSessionText) {
    const auto column = detail::read_string_dataset(g.get(), t.name, path);
    fit(column.size(), t.name);
    for (std::size_t i = 0; i < n; ++i) out[i].*t.member = column[i];
  }
  for (const SessionNumber& c : kSessionNumbers) {
    const auto column = detail::read_int64_dataset(g.get(), c.name, path);
    fit(column.size(), c.name);
    for (std::size_t i = 0; i < n; ++i) out[i].*c.member = column[i];
  }
  return out;
}

}  // namespace

struct detail::RunLogImpl {
  std::filesystem::path path;
  Handle file;
  Handle run;         // /runs/<name>
  Handle iterations;  // /runs/<name>/iterations
  std::array<Handle, kFields.size()> datasets;
  std::int64_t rows = 0;
  // open_resume_copy: the original's name until publish(); `path` is the copy's until then.
  std::filesystem::path replaces;
  std::unique_ptr<detail::ExclusiveFileLock> original_lock;  // the original's flock, until publish()
  // Every write is made inside space claimed before it (space_reservation.hpp).
  int fd = -1;  // HDF5's own descriptor of the file (sec2 driver); -1: none to claim through
  detail::SpaceReservation reservation;
  const char* sealed = nullptr;  // why nothing more is written, once a claim or a flush failed
  std::int64_t rows_flushed = 0;
  std::uint64_t unclaimed = 0;  // RunLog::unclaimed_bytes

  /// Closes everything, children before the file; returns false if closing the file failed
  /// (that is where a full disk shows up for data written since the last flush). A close that
  /// cannot claim the space of what it writes seals the file first: it keeps its last flush.
  bool close() noexcept {
    if (file.valid() && sealed == nullptr) {
      try {
        reserve(0);
      } catch (...) {
      }
    }
    for (Handle& d : datasets) d.reset();
    iterations.reset();
    run.reset();
    const bool ok = file.reset() && sealed == nullptr;
    reservation.release();
    return ok;
  }
  // An unpublished copy is removed: the original stays as it was.
  ~RunLogImpl() {
    close();
    if (!replaces.empty()) (void)::unlink(path.c_str());
  }

  void create_layout(const RunInfo& info);
  void attach(Handle opened);  // takes the writer's file handle, and its descriptor for claims
  void reserve(std::uint64_t raw_bytes);
  void flush();
  void seal(const char* why) noexcept;
  void measure_unclaimed();
  /// What one new chunk of every dataset may add to the chunk indexes (kIndexRoom).
  [[nodiscard]] std::uint64_t index_room() const noexcept;
  void open_run(const std::string& expected_name);  // opens `path` for writing: kResume
  void open_datasets();
  void set_extent(std::int64_t n);
};

namespace {

// The run group's attributes: identity, initial status and the creating session's provenance.
void write_run_attributes(hid_t r, const RunInfo& info, const std::filesystem::path& path) {
  const std::string version = info.spsarl_version.empty() ? kVersion : info.spsarl_version;
  detail::write_string_attribute(r, "name", info.name, path);
  detail::write_string_attribute(r, "config_toml", info.config_toml, path);
  detail::write_string_attribute(r, "config_resolved_toml", info.config_resolved_toml, path);
  detail::write_string_attribute(r, "config_hash", info.config_hash, path);
  detail::write_string_attribute(r, "spsarl_version", version, path);
  detail::write_uint64_attribute(r, "seed", info.seed, path);
  detail::write_string_attribute(r, "method", info.method, path);
  detail::write_string_attribute(r, "variant", info.variant, path);
  detail::write_string_attribute(r, "status", "running", path);
  detail::write_string_attribute(r, "status_message", "", path);
  detail::write_int64_attribute(r, "status_iteration", -1, path);
  for (const SessionText& t : kSessionText)
    if (std::string_view(t.name) != "spsarl_version")  // the run's spsarl_version is above
      detail::write_string_attribute(r, t.name, info.session.*t.member, path);
  detail::write_int64_attribute(r, "ranks", info.session.ranks, path);
}

// config/ (one attribute per resolved key), theta_layout/, theta_initial and sessions/.
void write_config_and_layout(hid_t r, const RunInfo& info, const std::filesystem::path& path) {
  {
    // Creation order is tracked so read_run returns the resolved values in the config's order.
    Handle gcpl = checked(H5Pcreate(H5P_GROUP_CREATE), path, "cannot create property list");
    check(H5Pset_attr_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), path,
          "cannot set attribute creation order");
    Handle config =
        checked(H5Gcreate2(r, "config", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), path, "cannot create group config");
    for (const auto& [key, value] : info.resolved) {
      if (detail::has_attribute(config.get(), key, path)) {
        throw RunLogError(path, "resolved config key '" + key + "' appears twice");
      }
      detail::write_string_attribute(config.get(), key, value, path);
    }
  }
  Handle layout = checked(H5Gcreate2(r, "theta_layout", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                          "cannot create group theta_layout");
  std::vector<std::string> names;
  std::vector<std::int64_t> offsets, rows_v, cols;
  for (const optim::Block& b : info.layout) {
    names.push_back(b.name);
    offsets.push_back(b.offset);
    rows_v.push_back(b.rows);
    cols.push_back(b.cols);
  }
  hid_t l = layout.get();
  detail::write_string_dataset(l, "names", names, path);
  detail::write_fixed_dataset(l, "offsets", H5T_NATIVE_INT64, H5T_STD_I64LE, offsets.data(), offsets.size(), path);
  detail::write_fixed_dataset(l, "rows", H5T_NATIVE_INT64, H5T_STD_I64LE, rows_v.data(), rows_v.size(), path);
  detail::write_fixed_dataset(l, "cols", H5T_NATIVE_INT64, H5T_STD_I64LE, cols.data(), cols.size(), path);
  detail::describe_dataset(l, "names", "", "name of each block of theta, in theta order", path);
  detail::describe_dataset(l, "offsets", "1", "index of the block's first entry in theta", path);
  detail::describe_dataset(l, "rows", "1", "rows of the block (stored column-major)", path);
  detail::describe_dataset(l, "cols", "1", "columns of the block (stored column-major)", path);
  detail::write_fixed_dataset(r, "theta_initial", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, info.theta_initial.data(),
                              static_cast<std::size_t>(info.theta_initial.size()), path);
  detail::describe_dataset(r, "theta_initial", "theta units",
                           "theta before the first iteration (blocks of theta_layout)", path);
  Handle sessions =
      checked(H5Gcreate2(r, "sessions", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path, "cannot create group sessions");
  write_sessions(sessions.get(), {info.session}, path);
}

}  // namespace

void detail::RunLogImpl::create_layout(const RunInfo& info) {
  hid_t f = file.get();
  detail::write_int64_attribute(f, "spsarl_schema_version", kSchemaVersion, path);
  detail::write_string_attribute(f, "spsarl_version", kVersion, path);
  Handle runs =
      checked(H5Gcreate2(f, "runs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path, "cannot create group /runs");
  run = checked(H5Gcreate2(runs.get(), info.name.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                "cannot create group /runs/" + info.name);
  hid_t r = run.get();
  write_run_attributes(r, info, path);
  write_config_and_layout(r, info, path);

  iterations = checked(H5Gcreate2(r, "iterations", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                       "cannot create group iterations");
  Handle dcpl = checked(H5Pcreate(H5P_DATASET_CREATE), path, "cannot create property list");
  hsize_t chunk[1] = {kChunkRows};
  check(H5Pset_chunk(dcpl.get(), 1, chunk), path, "cannot set chunking");
  // A checksum per chunk: flipped bytes in the rows are found on read (HDF5 checks it by default)
  // instead of being resumed as data. It costs 4 bytes a chunk and one pass over it per write.
  check(H5Pset_fletcher32(dcpl.get()), path, "cannot enable the Fletcher-32 checksum");
  hsize_t dims[1] = {0};
  hsize_t maxdims[1] = {H5S_UNLIMITED};
  Handle space = checked(H5Screate_simple(1, dims, maxdims), path, "cannot create dataspace");
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    hid_t ft = std::visit([](auto member) { return file_type<typename MemberType<decltype(member)>::type>(); },
                          kFields[i].member);
    datasets[i] =
        checked(H5Dcreate2(iterations.get(), kFields[i].name, ft, space.get(), H5P_DEFAULT, dcpl.get(), H5P_DEFAULT),
                path, std::string("cannot create dataset iterations/") + kFields[i].name);
    detail::describe_dataset(iterations.get(), kFields[i].name, kFields[i].units, kFields[i].description, path);
  }
  rows = 0;
}

void detail::RunLogImpl::open_run(const std::string& expected_name) {
  attach(open_file(path, /*writer=*/true));
  const std::string name = single_run_name(file.get(), path);
  if (name != expected_name)
    throw RunLogMismatchError(
        path, "holds run '" + name + "', not '" + expected_name + "'; resume needs the log of the same run");
  run = checked(H5Gopen2(file.get(), ("runs/" + name).c_str(), H5P_DEFAULT), path, "cannot open group /runs/" + name);
  open_datasets();
}

void detail::RunLogImpl::open_datasets() {
  iterations = checked(H5Gopen2(run.get(), "iterations", H5P_DEFAULT), path, "cannot open group iterations");
  std::int64_t n = -1;
  bool uneven = false;
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    const std::string name = kFields[i].name;
    if (!detail::has_link(iterations.get(), name, path)) {
      throw RunLogFormatError(path, "dataset iterations/" + name + " is missing");
    }
    datasets[i] =
        checked(H5Dopen2(iterations.get(), name.c_str(), H5P_DEFAULT), path, "cannot open dataset iterations/" + name);
    // A write that failed half-way (a full disk) can leave a dataset extended past the chunks
    // it stores: resume keeps what is stored (and then only the checkpoint's rows), rather than
    // refusing a run whose checkpoint and earlier rows are intact.
    const detail::DatasetLength d = detail::dataset_length_and_stored(datasets[i].get(), name, path);
    // Appends grow a dataset one row at a time, so a failed one leaves it at most a chunk past
    // what it stores. A longer claim is damage (a hand-made file can claim 2^40 rows, and
    // shrinking that back would walk every chunk it claims): refuse it, as readers do.
    if (d.claimed > d.stored + kChunkRows)
      throw RunLogFormatError(path, "dataset iterations/" + name + " claims " + std::to_string(d.claimed) +
                                        " rows but stores " + std::to_string(d.stored_bytes) +
                                        " bytes (damaged file?)");
    const auto len = static_cast<std::int64_t>(std::min(d.claimed, d.stored));
    if (len != static_cast<std::int64_t>(d.claimed) || (n >= 0 && len != n)) uneven = true;
    n = n < 0 ? len : std::min(n, len);
  }
  rows = n;
  rows_flushed = n;
  // Only a damaged file has datasets of different lengths; resume from their common prefix.
  if (uneven) set_extent(rows);
}

void detail::RunLogImpl::set_extent(std::int64_t n) {
  hsize_t dims[1] = {static_cast<hsize_t>(n)};
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    check(H5Dset_extent(datasets[i].get(), dims), path,
          std::string("cannot resize dataset iterations/") + kFields[i].name);
  }
}

namespace {
// What a flush writes past the end of allocation (EOA) it starts from. Metadata is placed when it
// is made, so it lies below that end; a chunk is placed when it is first flushed (HDF5's default
// for chunked data, kept: placing it when the rows reach it runs the checksum filter over a fill
// chunk at every row, 12% of a run that logs 20,000 short iterations). So a flush also places
// the chunks begun since the last one, each with room for the growth of its dataset's chunk
// index: the first chunk makes the root node, and a full node splits in two (measured: 4.3 KiB a
// dataset at a split, at irregular row counts). The slack covers a new block of each of HDF5's
// aggregators (metadata and small raw data, 2 KiB each) and their alignment.
constexpr std::uint64_t kIndexRoom = 6 * 1024;
constexpr std::uint64_t kClaimSlack = 8 * 1024;

// One chunk of every iteration dataset: its rows and the Fletcher-32 checksum.
std::uint64_t chunk_round_bytes() {
  std::uint64_t bytes = 0;
  for (const Field& f : kFields)
    bytes += std::visit(
        [](auto member) { return kChunkRows * sizeof(typename MemberType<decltype(member)>::type) + 4; }, f.member);
  return bytes;
}

std::uint64_t chunks_for(std::int64_t rows) { return (static_cast<std::uint64_t>(rows) + kChunkRows - 1) / kChunkRows; }
}  // namespace

void detail::RunLogImpl::attach(Handle opened) {
  file = std::move(opened);
  const Handle fapl(H5Fget_access_plist(file.get()));
  void* handle = nullptr;
  if (fapl.valid() && H5Pget_driver(fapl.get()) == H5FD_SEC2 &&
      H5Fget_vfd_handle(file.get(), fapl.get(), &handle) >= 0 && handle != nullptr)
    fd = *static_cast<int*>(handle);
  H5Eclear2(H5E_DEFAULT);
  reservation = detail::SpaceReservation(fd);
}

void detail::RunLogImpl::reserve(std::uint64_t raw_bytes) {
  if (sealed != nullptr) throw RunLogError(path, sealed);
  haddr_t eoa = 0;
  if (H5Fget_eoa(file.get(), &eoa) < 0) fail(path, "cannot read its allocated size");
  // The chunks begun since the last flush (rows_flushed: all of them placed by then).
  const std::uint64_t begun = rows > rows_flushed ? chunks_for(rows) - chunks_for(rows_flushed) : 0;
  try {
    reservation.reserve_to(
        static_cast<std::uint64_t>(eoa) + raw_bytes + begun * (chunk_round_bytes() + index_room()) + kClaimSlack, path);
  } catch (const RunLogError&) {
    seal("not written since a claim of disk space for it failed; it holds its last flush");
    throw;
  }
}

void detail::RunLogImpl::flush() {
  reserve(0);
  if (H5Fflush(file.get(), H5F_SCOPE_LOCAL) < 0) {
    // Part of the flush's pass may be on disk; another attempt (the close's) would write more
    // of it over that. Better the file as it is, with the last flush's state where it was kept.
    seal("not written since a flush of it failed");
    fail(path, "cannot flush file");
  }
  rows_flushed = rows;
  measure_unclaimed();
}

std::uint64_t detail::RunLogImpl::index_room() const noexcept { return kFields.size() * kIndexRoom; }

void detail::RunLogImpl::measure_unclaimed() {
  haddr_t eoa = 0;
  if (!reservation.claiming() || H5Fget_eoa(file.get(), &eoa) < 0) return;
  if (const std::uint64_t end = reservation.reserved_end(); eoa > end) unclaimed = std::max(unclaimed, eoa - end);
  unclaimed = std::max(unclaimed, reservation.shortfall());  // claimed, but the blocks are gone
}

void detail::RunLogImpl::seal(const char* why) noexcept {
  if (sealed == nullptr) sealed = why;
  reservation.seal(fd);
}

RunLog::RunLog(std::unique_ptr<detail::RunLogImpl> impl) : impl_(std::move(impl)) {}
RunLog::RunLog(RunLog&&) noexcept = default;
RunLog& RunLog::operator=(RunLog&&) noexcept = default;
RunLog::~RunLog() = default;

RunLog RunLog::open(const std::filesystem::path& path, const RunInfo& info, OpenMode mode) {
  detail::silence_hdf5_errors();
  if (info.name.empty() || info.name.find('/') != std::string::npos || info.name == "." || info.name == "..") {
    throw RunLogError(path, "invalid run name '" + info.name + "' (must be non-empty, no '/')");
  }
  auto impl = std::make_unique<detail::RunLogImpl>();
  impl->path = path;
  std::error_code ec;
  if (mode == OpenMode::kResume) {
    detail::require_not_open_elsewhere(path);
    impl->open_run(info.name);
    return RunLog(std::move(impl));
  }

  if (mode == OpenMode::kOverwrite) return create_replacing(path, info);
  if (std::filesystem::exists(path, ec)) throw RunLogExistsError(path, "file exists; pass --overwrite to replace it");
  // Claim the name first (O_EXCL: a file that appeared since the check above is never
  // clobbered), then let HDF5 write the layout into the empty file this process owns: a creation
  // that fails half-way (a full disk while HDF5 writes the superblock) then removes it, and
  // HDF5's messages name the real file.
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
  if (fd < 0) {
    const int e = errno;
    if (e == EEXIST) throw RunLogExistsError(path, "file exists; pass --overwrite to replace it");
    throw RunLogError(path, std::string("cannot create file: ") + std::strerror(e));
  }
  ::close(fd);
  return create_new(path, path, info, /*claimed=*/true);
}

RunLog RunLog::create_new(const std::filesystem::path& path, const std::filesystem::path& create_at,
                          const RunInfo& info, bool claimed) {
  auto impl = std::make_unique<detail::RunLogImpl>();
  impl->path = path;
  std::error_code ec;
  Handle fapl = file_access(path, /*writer=*/true);
  // H5F_ACC_EXCL: never truncate an existing file, even one that appeared after a check; the
  // one exception is the empty file the caller just claimed for this call.
  hid_t id = H5Fcreate(create_at.c_str(), claimed ? H5F_ACC_TRUNC : H5F_ACC_EXCL, H5P_DEFAULT, fapl.get());
  if (id < 0) {
    // `create_at` is this process's own (claimed, or a temporary name removed before): if it
    // exists, this call or the caller made it (e.g. ENOSPC writing the superblock).
    std::filesystem::remove(create_at, ec);
    fail(path, "cannot create file");
  }
  impl->attach(Handle(id));
  try {
    impl->create_layout(info);
    impl->flush();
  } catch (...) {
    impl.reset();  // closes the file before it is removed
    std::filesystem::remove(create_at, ec);
    throw;
  }
  return RunLog(std::move(impl));
}

std::string describe_non_run_log(const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec || size == 0) return "";  // absent (nothing to replace) or empty (nothing to lose)
  detail::silence_hdf5_errors();
  detail::require_not_open_elsewhere(path);  // "open in another process", not "damaged"
  if (H5Fis_hdf5(path.c_str()) > 0) {
    Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
    H5Eclear2(H5E_DEFAULT);
    if (!f.valid()) {
      // A log cut short (a full disk, `ulimit -f` during its first flush) no longer opens, but the
      // root group's attribute names are still among its first bytes.
      std::string bytes(std::size_t{1} << 20, '\0');
      std::FILE* in = std::fopen(path.c_str(), "rb");
      bytes.resize(in ? std::fread(bytes.data(), 1, bytes.size(), in) : 0);
      if (in) std::fclose(in);
      if (bytes.find("spsarl_schema_version") != std::string::npos) return "";
      if (bytes.find("spsarl_eval_schema_version") != std::string::npos)
        return "a damaged spsarl evaluation file (spsarl evaluate --out)";
      return "a damaged or unreadable HDF5 file (not recognisable as a run log)";
    }
    const auto has = [&](const char* attribute) {
      const htri_t r = H5Aexists(f.get(), attribute);
      H5Eclear2(H5E_DEFAULT);
      return r > 0;
    };
    if (has("spsarl_schema_version")) return "";
    if (has("spsarl_eval_schema_version")) return "an spsarl evaluation file (spsarl evaluate --out)";
    return "an HDF5 file of another kind";
  }
  H5Eclear2(H5E_DEFAULT);
  char head[256] = {};
  std::FILE* in = std::fopen(path.c_str(), "rb");
  const std::size_t n = in ? std::fread(head, 1, sizeof head, in) : 0;
  if (in) std::fclose(in);
  const std::string_view start(head, n);
  if (start.starts_with("spsarl-checkpoint")) return "an spsarl checkpoint";
  if (start.find("spsarl-sweep-manifest") != std::string_view::npos) return "an spsarl sweep manifest";
  const bool text = std::all_of(start.begin(), start.end(), [](char c) {
    const auto u = static_cast<unsigned char>(c);
    return u >= 0x20 || c == '\n' || c == '\r' || c == '\t' || u >= 0x80;
  });
  if (path.extension() == ".toml") return text ? "a TOML file (a config?)" : "a file named .toml";
  return text ? "a text file" : "a file that is not HDF5";
}

RunLog RunLog::create_replacing(const std::filesystem::path& path, const RunInfo& info) {
  // Only a regular file is ever replaced: renaming over /dev/full or a FIFO would destroy it.
  std::error_code st_ec;
  const auto type = std::filesystem::symlink_status(path, st_ec).type();
  if (type == std::filesystem::file_type::symlink)
    throw RunLogError(path, "is a symbolic link; --overwrite needs the path of the file itself");
  if (type != std::filesystem::file_type::not_found && type != std::filesystem::file_type::regular)
    throw RunLogError(path, "exists and is not a regular file; refusing to replace it");
  // A run log only: `--out notes.txt --overwrite` must not replace the notes. Checked before the
  // lock is taken (HDF5's own lock of the probe would conflict with it).
  if (const std::string what = describe_non_run_log(path); !what.empty())
    throw RunLogError(path, "exists and is " + what +
                                ", not an spsarl run log; --overwrite replaces only run "
                                "logs: choose another --out (or remove the file yourself); nothing was changed");
  const detail::ExclusiveFileLock old(path);  // held until the old file is replaced
  // The `.new.<pid>` files of earlier --overwrite runs killed before their clean-up (kill -9).
  (void)remove_stale_pid_temps(path, ".new.");
  const std::filesystem::path tmp = pid_temp_path(path, ".new.");
  // Claimed with create_temp_file (never through a symbolic link at the name), then filled by HDF5.
  if (const int fd = create_temp_file(tmp, 0666); fd >= 0)
    ::close(fd);
  else
    throw RunLogError(path, "cannot create file (its temporary " + tmp.string() + "): " + std::strerror(-fd));
  std::error_code ec;
  RunLog log = create_new(path, tmp, info, /*claimed=*/true);
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    log.impl_.reset();
    std::filesystem::remove(tmp, ec);
    throw RunLogError(path, std::string("cannot replace the old log: ") + std::strerror(e));
  }
  detail::sync_parent_directory(path);
  return log;
}

namespace {

// A descriptor closed on scope exit (the resume's copy).
struct ResumeCopyFd {
  int fd = -1;
  ResumeCopyFd() = default;
  explicit ResumeCopyFd(int f) : fd(f) {}
  ResumeCopyFd(const ResumeCopyFd&) = delete;
  ResumeCopyFd& operator=(const ResumeCopyFd&) = delete;
  ~ResumeCopyFd() {
    if (fd >= 0) ::close(fd);
  }
};

// "92 KiB", "512.0 MiB": the free-space figures of the resume's refusal (`up`: round up).
std::string resume_copy_size_text(std::uintmax_t bytes, bool up) {
  if (bytes < (std::uintmax_t{1} << 20)) return std::to_string(up ? (bytes + 1023) / 1024 : bytes / 1024) + " KiB";
  const double tenths = static_cast<double>(bytes) / (1 << 20) * 10;
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MiB", (up ? std::ceil(tenths) : std::floor(tenths)) / 10);
  return text;
}

// Copies the `size` bytes of `in` to the empty file `out`: in the kernel where it can
// (copy_file_range; a reflink on file systems with them), else through a buffer. 0 or an errno.
int copy_log_bytes(int in, int out, std::uintmax_t size) {
  std::uintmax_t done = 0;
  bool kernel = true;
  std::vector<char> buffer;
  while (done < size) {
    ssize_t n = 0;
    if (kernel) {
      n = ::copy_file_range(in, nullptr, out, nullptr,
                            static_cast<std::size_t>(std::min<std::uintmax_t>(size - done, 1u << 30)), 0);
      if (n < 0 && (errno == EXDEV || errno == ENOSYS || errno == EINVAL || errno == EOPNOTSUPP || errno == EPERM)) {
        kernel = false;  // the offsets are where copy_file_range left them
        continue;
      }
    } else {
      if (buffer.empty()) buffer.resize(std::size_t{1} << 20);
      n = ::read(in, buffer.data(), buffer.size());
      for (ssize_t written = 0; n > 0 && written < n;) {
        const ssize_t w = ::write(out, buffer.data() + written, static_cast<std::size_t>(n - written));
        if (w < 0 && errno == EINTR) continue;
        if (w < 0) return errno;
        written += w;
      }
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return errno;
    if (n == 0) return EIO;  // the log got shorter while it was copied
    done += static_cast<std::uintmax_t>(n);
  }
  return 0;
}

}  // namespace

RunLog RunLog::open_resume_copy(const std::filesystem::path& path, const RunInfo& info) {
  detail::silence_hdf5_errors();
  std::error_code ec;
  // Through a symbolic link the log is the link's target: the copy goes beside it and replaces
  // it, and the link stays as it is.
  std::filesystem::path target = path;
  if (std::filesystem::is_symlink(path, ec)) {
    target = std::filesystem::canonical(path, ec);
    if (ec) throw RunLogError(path, "cannot follow the symbolic link: " + ec.message());
  }
  require_access(target, /*writer=*/true);  // EROFS, EACCES: named as a resume in place would
  const ResumeCopyFd in(::open(target.c_str(), O_RDONLY | O_CLOEXEC));
  struct stat st {};
  if (in.fd < 0 || ::fstat(in.fd, &st) != 0)
    throw RunLogError(target, std::string("cannot open it for reading: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw RunLogError(target, "is not a regular file; a resume needs the log file itself");
  // Held until publish(): no HDF5 reader or writer gets the original while it is copied and replaced.
  auto lock = std::make_unique<detail::ExclusiveFileLock>(target);
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  const std::filesystem::path dir = target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path();
  struct statvfs fs {};
  if (::statvfs(dir.c_str(), &fs) == 0) {
    // Root may use the blocks reserved for it; anyone else only the available ones.
    const std::uintmax_t free_bytes =
        static_cast<std::uintmax_t>(::geteuid() == 0 ? fs.f_bfree : fs.f_bavail) * fs.f_frsize;
    if (free_bytes < size)
      throw RunLogError(target, "needs " + resume_copy_size_text(size, true) +
                                    " free beside it for the resume's copy, " +
                                    resume_copy_size_text(free_bytes, false) + " free (No space left on device)");
  }
  (void)remove_stale_pid_temps(target, ".new.");  // copies left by resumes killed with -9
  const std::filesystem::path tmp = pid_temp_path(target, ".new.");
  auto impl = std::make_unique<detail::RunLogImpl>();
  impl->path = tmp;
  const mode_t mode = st.st_mode & 07777;
  ResumeCopyFd out(create_temp_file(tmp, mode));
  if (out.fd < 0)
    throw RunLogError(target, "cannot create the resume's copy " + tmp.string() + ": " + std::strerror(-out.fd));
  impl->replaces = target;  // from here on the copy is removed unless published
  // The copy keeps the log's owner (where this process may set it) and mode (not the umask's).
  if (st.st_uid != ::geteuid() || st.st_gid != ::getegid()) (void)::fchown(out.fd, st.st_uid, st.st_gid);
  if (::fchmod(out.fd, mode) != 0)
    throw RunLogError(target, "cannot set the mode of the resume's copy " + tmp.string() + ": " + std::strerror(errno));
  if (const int e = copy_log_bytes(in.fd, out.fd, size); e != 0)
    throw RunLogError(target, "cannot copy it to " + tmp.string() + " for the resume: " + std::strerror(e));
  if (::fsync(out.fd) != 0)
    throw RunLogError(target, "cannot sync the resume's copy " + tmp.string() + ": " + std::strerror(errno));
  const int fd = std::exchange(out.fd, -1);
  if (::close(fd) != 0)
    throw RunLogError(target, "cannot close the resume's copy " + tmp.string() + ": " + std::strerror(errno));
  impl->original_lock = std::move(lock);
  impl->open_run(info.name);
  return RunLog(std::move(impl));
}

namespace {
detail::RunLogImpl& live(const std::unique_ptr<detail::RunLogImpl>& impl) {
  if (!impl || !impl->file.valid()) {
    throw RunLogError(impl ? impl->path : std::filesystem::path{}, "run log is closed");
  }
  return *impl;
}
}  // namespace

void RunLog::append(const IterationStats& r) {
  detail::RunLogImpl& m = live(impl_);
  hsize_t n = static_cast<hsize_t>(m.rows);
  m.set_extent(m.rows + 1);
  hsize_t start[1] = {n};
  hsize_t count[1] = {1};
  Handle mem = checked(H5Screate_simple(1, count, nullptr), m.path, "cannot create dataspace");
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    hid_t ds = m.datasets[i].get();
    Handle space = checked(H5Dget_space(ds), m.path, "cannot get dataspace");
    check(H5Sselect_hyperslab(space.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), m.path,
          "cannot select row");
    std::visit(
        [&](auto member) {
          using T = typename MemberType<decltype(member)>::type;
          const T value = r.*member;
          check(H5Dwrite(ds, native_type<T>(), mem.get(), space.get(), H5P_DEFAULT, &value), m.path,
                std::string("cannot write iterations/") + kFields[i].name);
        },
        kFields[i].member);
  }
  ++m.rows;
}

void RunLog::flush() { live(impl_).flush(); }

void RunLog::publish() {
  detail::RunLogImpl& m = live(impl_);
  if (m.replaces.empty()) return;
  m.flush();
  {
    // Durable before it is renamed: a power loss must not leave the name on a half-written copy.
    const ResumeCopyFd fd(::open(m.path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.fd < 0 || ::fsync(fd.fd) != 0)
      throw RunLogError(m.path, std::string("cannot sync file: ") + std::strerror(errno));
  }
  if (::rename(m.path.c_str(), m.replaces.c_str()) != 0)
    throw RunLogError(m.path, "cannot rename it over " + m.replaces.string() + ": " + std::strerror(errno));
  m.path = std::exchange(m.replaces, {});  // the handle stays valid: the same inode, now `path`
  m.original_lock.reset();
  detail::sync_parent_directory(m.path);
}

std::int64_t RunLog::rows() const { return live(impl_).rows; }

void RunLog::truncate(std::int64_t n_rows) {
  detail::RunLogImpl& m = live(impl_);
  if (n_rows < 0 || n_rows > m.rows) {
    throw RunLogError(m.path,
                      "cannot truncate to " + std::to_string(n_rows) + " rows: log has " + std::to_string(m.rows));
  }
  m.set_extent(n_rows);
  m.rows = n_rows;
  flush();
}

void RunLog::set_status(std::string_view status, std::string_view message, std::int64_t iteration) {
  detail::RunLogImpl& m = live(impl_);
  if (!contains(kStatuses, status)) {
    throw RunLogError(
        m.path, "unknown status '" + std::string(status) + "' (running, completed, diverged, failed, interrupted)");
  }
  detail::write_string_attribute(m.run.get(), "status", status, m.path);
  detail::write_string_attribute(m.run.get(), "status_message", message, m.path);
  detail::write_int64_attribute(m.run.get(), "status_iteration", iteration, m.path);
  flush();  // the status is what a reader checks to see how a run ended
}

void RunLog::write_theta_final(const Eigen::VectorXd& theta) {
  detail::RunLogImpl& m = live(impl_);
  m.reserve(sizeof(double) * static_cast<std::uint64_t>(theta.size()));  // raw data is written at once
  detail::write_fixed_dataset(m.run.get(), "theta_final", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, theta.data(),
                              static_cast<std::size_t>(theta.size()), m.path);
  detail::describe_dataset(m.run.get(), "theta_final", "theta units",
                           "theta at the end of the last session (blocks of theta_layout)", m.path);
}

void RunLog::write_theta_best(const BestTheta& best, bool theta_changed) {
  detail::RunLogImpl& m = live(impl_);
  // Claimed after each of its flushes: a flush may place chunks, and the values come after it.
  const std::uint64_t raw =
      sizeof(double) * static_cast<std::uint64_t>(best.theta.size() + best.observation_stats.size());
  detail::write_theta_best(
      m.run.get(), best, theta_changed,
      [&m, raw] {
        m.flush();
        m.reserve(raw);
      },
      m.path);
}

void RunLog::add_session(const SessionInfo& session) {
  detail::RunLogImpl& m = live(impl_);
  std::vector<SessionInfo> all = read_sessions(m.run.get(), m.path);
  all.push_back(session);
  // The columns' raw data: a 16-byte heap reference per string, 8 bytes per number.
  m.reserve(all.size() * (16 * kSessionText.size() + 8 * kSessionNumbers.size()));
  Handle g = detail::has_link(m.run.get(), "sessions", m.path)
                 ? checked(H5Gopen2(m.run.get(), "sessions", H5P_DEFAULT), m.path, "cannot open group sessions")
                 : checked(H5Gcreate2(m.run.get(), "sessions", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), m.path,
                           "cannot create group sessions");
  write_sessions(g.get(), all, m.path);
}

namespace {
void check_attribute_key(const detail::RunLogImpl& m, std::string_view key) {
  if (key.empty() || contains(kRunAttributes, key)) {
    throw RunLogError(m.path, "attribute name '" + std::string(key) + "' is empty or reserved by the run log schema");
  }
}
}  // namespace

void RunLog::set_attribute(std::string_view key, std::string_view value) {
  detail::RunLogImpl& m = live(impl_);
  check_attribute_key(m, key);
  detail::write_string_attribute(m.run.get(), std::string(key), value, m.path);
}

void RunLog::set_attribute(std::string_view key, double value) {
  detail::RunLogImpl& m = live(impl_);
  check_attribute_key(m, key);
  detail::write_double_attribute(m.run.get(), std::string(key), value, m.path);
}

void RunLog::set_attribute(std::string_view key, std::int64_t value) {
  detail::RunLogImpl& m = live(impl_);
  check_attribute_key(m, key);
  detail::write_int64_attribute(m.run.get(), std::string(key), value, m.path);
}

namespace {
void check_vector_name(const detail::RunLogImpl& m, std::string_view name) {
  if (name.empty() || name.find('/') != std::string_view::npos || name == "." || contains(kRunLinks, name)) {
    throw RunLogError(m.path,
                      "dataset name '" + std::string(name) + "' is empty, contains '/', or is reserved by the schema");
  }
}
}  // namespace

void RunLog::write_vector(std::string_view name, const std::vector<double>& v, std::string_view units,
                          std::string_view description) {
  detail::RunLogImpl& m = live(impl_);
  check_vector_name(m, name);
  m.reserve(sizeof(double) * v.size());
  detail::write_fixed_dataset(m.run.get(), std::string(name), H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, v.data(), v.size(),
                              m.path);
  detail::describe_dataset(m.run.get(), std::string(name), units, description, m.path);
}

void RunLog::write_vector(std::string_view name, const std::vector<std::int64_t>& v, std::string_view units,
                          std::string_view description) {
  detail::RunLogImpl& m = live(impl_);
  check_vector_name(m, name);
  m.reserve(sizeof(std::int64_t) * v.size());
  detail::write_fixed_dataset(m.run.get(), std::string(name), H5T_NATIVE_INT64, H5T_STD_I64LE, v.data(), v.size(),
                              m.path);
  detail::describe_dataset(m.run.get(), std::string(name), units, description, m.path);
}

void RunLog::close() {
  detail::RunLogImpl& m = live(impl_);
  m.flush();
  if (!m.close()) fail(m.path, "cannot close file");
}

std::uint64_t RunLog::claim_margin(std::int64_t rows_per_flush) noexcept {
  // r rows begin at most ceil(r / 256) chunks of each dataset.
  return chunks_for(std::max<std::int64_t>(rows_per_flush, 1)) * (chunk_round_bytes() + kFields.size() * kIndexRoom) +
         kClaimSlack;
}

std::uint64_t RunLog::unclaimed_bytes() const { return live(impl_).unclaimed; }

const std::filesystem::path& RunLog::path() const {
  if (!impl_) throw RunLogError({}, "run log was moved from");
  return impl_->path;
}

namespace {

// The run group's attributes: RunInfo's identity, the status, and the extras.
void read_run_attributes(hid_t r, const std::filesystem::path& path, RunContents& out) {
  RunInfo& info = out.info;
  info.name = detail::read_string_attribute(r, "name", path);
  info.config_toml = detail::read_string_attribute(r, "config_toml", path);
  // Absent in logs written before it existed: the config/ group has the same values.
  if (detail::has_attribute(r, "config_resolved_toml", path))
    info.config_resolved_toml = detail::read_string_attribute(r, "config_resolved_toml", path);
  info.config_hash = detail::read_string_attribute(r, "config_hash", path);
  info.spsarl_version = detail::read_string_attribute(r, "spsarl_version", path);
  info.seed = detail::read_uint64_attribute(r, "seed", path);
  info.method = detail::read_string_attribute(r, "method", path);
  info.variant = detail::read_string_attribute(r, "variant", path);
  out.status = detail::read_string_attribute(r, "status", path);
  out.status_message = detail::read_string_attribute(r, "status_message", path);
  out.status_iteration = detail::read_int64_attribute(r, "status_iteration", path);
  // The creating session's provenance; a v1 log has none of it (fields stay empty, ranks 0).
  SessionInfo& session = info.session;
  session.spsarl_version = info.spsarl_version;
  session.ranks = 0;
  for (const SessionText& t : kSessionText)
    if (std::string_view(t.name) != "spsarl_version" && detail::has_attribute(r, t.name, path))
      session.*t.member = detail::read_string_attribute(r, t.name, path);
  if (detail::has_attribute(r, "ranks", path)) session.ranks = detail::read_int64_attribute(r, "ranks", path);
  for (const std::string& key : detail::attribute_names(r, path)) {
    if (contains(kRunAttributes, key)) continue;
    const H5T_class_t kind = detail::attribute_class(r, key, path);
    if (kind == H5T_STRING) {
      out.text_attributes[key] = detail::read_string_attribute(r, key, path);
      continue;
    }
    // Counts are int64 since schema v2 (float64 before): both are numbers to a reader.
    out.number_attributes[key] = detail::read_double_attribute(r, key, path);
    if (kind == H5T_INTEGER) out.integer_attributes[key] = detail::read_int64_attribute(r, key, path);
  }
}

// The resolved config: one attribute per key of the config/ group.
void read_resolved(hid_t r, const std::filesystem::path& path, RunInfo& info) {
  if (!detail::has_link(r, "config", path)) throw RunLogFormatError(path, "group config is missing");
  Handle config = checked(H5Gopen2(r, "config", H5P_DEFAULT), path, "cannot open group config");
  for (const std::string& key : detail::attribute_names(config.get(), path)) {
    info.resolved.emplace_back(key, detail::read_string_attribute(config.get(), key, path));
  }
}

// The resolved config and θ's block layout.
void read_config_and_layout(hid_t r, const std::filesystem::path& path, RunInfo& info) {
  read_resolved(r, path, info);
  {
    Handle layout = checked(H5Gopen2(r, "theta_layout", H5P_DEFAULT), path, "cannot open group theta_layout");
    hid_t l = layout.get();
    auto names = detail::read_string_dataset(l, "names", path);
    auto offsets = detail::read_int64_dataset(l, "offsets", path);
    auto rows = detail::read_int64_dataset(l, "rows", path);
    auto cols = detail::read_int64_dataset(l, "cols", path);
    if (offsets.size() != names.size() || rows.size() != names.size() || cols.size() != names.size()) {
      throw RunLogFormatError(path, "theta_layout datasets differ in length");
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      info.layout.push_back(optim::Block{names[i], offsets[i], rows[i], cols[i]});
    }
  }
}

// Every iteration dataset, as rows (the common prefix if they differ in length).
std::vector<IterationStats> read_rows(hid_t r, const std::filesystem::path& path) {
  std::vector<IterationStats> rows;
  Handle iterations = checked(H5Gopen2(r, "iterations", H5P_DEFAULT), path, "cannot open group iterations");
  std::size_t n = 0;
  bool first = true;
  std::vector<std::variant<std::vector<std::int64_t>, std::vector<double>, std::vector<std::int32_t>>> columns;
  for (const Field& field : kFields) {
    std::visit(
        [&](auto member) {
          using T = typename MemberType<decltype(member)>::type;
          const std::string fname = field.name;
          if (!detail::has_link(iterations.get(), fname, path)) {
            throw RunLogFormatError(path, "dataset iterations/" + fname + " is missing");
          }
          Handle ds = checked(H5Dopen2(iterations.get(), fname.c_str(), H5P_DEFAULT), path,
                              "cannot open dataset iterations/" + fname);
          // The stored prefix only: a write that failed half-way (a full disk) can leave a
          // dataset extended past the chunks it stores, and a damaged file can claim 2^64 rows;
          // neither may cost the rows before it (a resume keeps the checkpoint's).
          const detail::DatasetLength d = detail::dataset_length_and_stored(ds.get(), fname, path);
          std::vector<T> col(std::min(d.claimed, d.stored));
          if (!col.empty()) {
            hsize_t count[1] = {static_cast<hsize_t>(col.size())};
            Handle mem = checked(H5Screate_simple(1, count, nullptr), path, "cannot create dataspace");
            Handle file = checked(H5Dget_space(ds.get()), path, "cannot get dataspace");
            hsize_t start[1] = {0};
            check(H5Sselect_hyperslab(file.get(), H5S_SELECT_SET, start, nullptr, count, nullptr), path,
                  "cannot select rows");
            if (H5Dread(ds.get(), native_type<T>(), mem.get(), file.get(), H5P_DEFAULT, col.data()) < 0) {
              const std::string why = detail::hdf5_error_text();
              if (why.find("Fletcher32") != std::string::npos)
                throw RunLogFormatError(path, "the rows of iterations/" + fname +
                                                  " fail their Fletcher-32 "
                                                  "checksum: the file's bytes were damaged on disk or in transfer");
              throw RunLogError(path, "cannot read dataset iterations/" + fname + (why.empty() ? "" : ": " + why));
            }
          }
          n = first ? col.size() : std::min(n, col.size());
          first = false;
          columns.emplace_back(std::move(col));
        },
        field.member);
  }
  rows.resize(n);
  for (std::size_t i = 0; i < kFields.size(); ++i) {
    std::visit(
        [&](auto member) {
          using T = typename MemberType<decltype(member)>::type;
          const auto& col = std::get<std::vector<T>>(columns[i]);
          for (std::size_t k = 0; k < n; ++k) rows[k].*member = col[k];
        },
        kFields[i].member);
  }

  return rows;
}

}  // namespace

RunInfo read_run_info(const std::filesystem::path& path) {
  detail::silence_hdf5_errors();
  Handle file = open_file(path, /*writer=*/false);
  const std::string name = single_run_name(file.get(), path);
  Handle run =
      checked(H5Gopen2(file.get(), ("runs/" + name).c_str(), H5P_DEFAULT), path, "cannot open group /runs/" + name);
  RunContents out;
  read_run_attributes(run.get(), path, out);
  read_resolved(run.get(), path, out.info);
  return std::move(out.info);
}

bool has_hdf5_signature(const std::filesystem::path& path) {
  static constexpr std::array<char, 8> kSignature = {'\x89', 'H', 'D', 'F', '\r', '\n', '\x1a', '\n'};
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  bool found = false;
  // HDF5 looks at 0, then at every power of two from 512 on (a user block's possible sizes).
  for (long offset = 0; !found && offset >= 0; offset = offset == 0 ? 512 : offset * 2) {
    std::array<char, 8> head{};
    if (std::fseek(f, offset, SEEK_SET) != 0 || std::fread(head.data(), 1, head.size(), f) != head.size()) break;
    found = head == kSignature;
  }
  std::fclose(f);
  return found;
}

RunContents read_run(const std::filesystem::path& path) {
  detail::silence_hdf5_errors();
  Handle file = open_file(path, /*writer=*/false);
  const std::string name = single_run_name(file.get(), path);
  Handle run =
      checked(H5Gopen2(file.get(), ("runs/" + name).c_str(), H5P_DEFAULT), path, "cannot open group /runs/" + name);
  hid_t r = run.get();
  RunContents out;
  read_run_attributes(r, path, out);
  read_config_and_layout(r, path, out.info);
  RunInfo& info = out.info;
  auto to_vector = [](const std::vector<double>& v) {
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
  };
  info.theta_initial = to_vector(detail::read_double_dataset(r, "theta_initial", path));
  if (detail::has_link(r, "theta_final", path)) {
    out.theta_final = to_vector(detail::read_double_dataset(r, "theta_final", path));
  }
  out.theta_best = detail::read_theta_best(r, path);

  out.rows = read_rows(r, path);
  out.sessions = read_sessions(r, path);
  for (const std::string& link : detail::link_names(r, path)) {
    if (contains(kRunLinks, link)) continue;
    out.vectors[link] = detail::read_double_dataset(r, link, path);
  }
  return out;
}

}  // namespace spsarl::io
