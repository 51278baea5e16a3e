// The sweep manifest: what a sweep planned and how far each run got, in one JSON file that any
// group root may update. Updates take an exclusive POSIX record lock (fcntl, which NFS and
// Lustre with `flock` mounts honour across nodes), read the current file, change one entry and
// replace the file by a fsynced temporary, so a reader never sees a half-written manifest and
// no group's update overwrites another's.
#include "sweep_manifest.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "json.hpp"
#include "spsarl/core/hash.hpp"
#include "spsarl/core/temp_file.hpp"
#include "spsarl/core/utc_time.hpp"
#include "spsarl/version.hpp"  // generated: kVersion

namespace spsarl::run::detail {
namespace {

constexpr const char* kFormat = "spsarl-sweep-manifest";
constexpr int kFormatVersion = 1;

std::filesystem::path manifest_path(const std::filesystem::path& dir) {
  return dir / kManifestName;
}

[[noreturn]] void fail(const std::filesystem::path& p, const std::string& what) {
  throw std::runtime_error(fmt::format("sweep manifest {}: {}", p.string(), what));
}

json::Value read_manifest(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) fail(p, "cannot be read");
  std::ostringstream text;
  text << in.rdbuf();
  json::Value v;
  try {
    v = json::parse(text.str());
  } catch (const std::exception& e) {
    fail(p, e.what());
  }
  if (!v.is_object() || v.value("format", json::Value()) != kFormat || !v.contains("runs") || !v.at("runs").is_array())
    fail(p,
         "not an spsarl sweep manifest (no \"format\": \"spsarl-sweep-manifest\" with a \"runs\" "
         "list)");
  return v;
}

// Write to a temporary beside it, fsync, rename: the manifest is always a whole file.
void replace_manifest(const std::filesystem::path& p, const json::Value& v) {
  const std::string text = json::write(v);
  const std::filesystem::path tmp = p.string() + ".tmp";
  const int fd = create_temp_file(tmp);  // never through a symbolic link left at the name
  if (fd < 0) fail(tmp, std::strerror(-fd));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = errno;
      ::close(fd);
      fail(tmp, std::strerror(err));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) fail(tmp, std::strerror(errno));
  std::error_code ec;
  std::filesystem::rename(tmp, p, ec);
  if (ec) fail(p, ec.message());
}

// An exclusive lock on `<manifest>.lock` for the lifetime of the object.
class ManifestLock {
 public:
  explicit ManifestLock(const std::filesystem::path& manifest)
      : path_(manifest.string() + ".lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0) fail(path_, std::strerror(errno));
    struct flock l {};
    l.l_type = F_WRLCK;
    l.l_whence = SEEK_SET;
    while (::fcntl(fd_, F_SETLKW, &l) != 0) {
      if (errno == EINTR) continue;  // a stop signal: the update still has to be made
      const int err = errno;
      ::close(fd_);
      fail(path_, fmt::format("cannot be locked: {}", std::strerror(err)));
    }
  }
  ~ManifestLock() { ::close(fd_); }  // closing releases the lock
  ManifestLock(const ManifestLock&) = delete;
  ManifestLock& operator=(const ManifestLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

json::Value grid_object(const GridPoint& point) {
  json::Value grid = json::Value::object();
  for (const auto& [key, value] : point) grid[key] = value;
  return grid;
}

json::Value run_entry(std::size_t index, const SweepRun& r) {
  return json::Value{{"index", static_cast<std::uint64_t>(index)},
                     {"name", r.name},
                     {"log", r.out.filename().string()},
                     {"config", r.config.string()},
                     {"config_hash", r.config_hash},
                     {"seed", r.seed},
                     {"variant", r.variant},
                     {"grid", grid_object(r.grid)},
                     {"status", "planned"},
                     {"message", ""},
                     {"exit_code", nullptr},
                     {"updated", utc_timestamp()}};
}

json::Value fresh_manifest(const SweepOptions& o, const std::vector<SweepRun>& runs, int ranks) {
  json::Value list = json::Value::array();
  for (std::size_t i = 0; i < runs.size(); ++i) list.push_back(run_entry(i, runs[i]));
  return json::Value{{"format", kFormat},
                     {"format_version", kFormatVersion},
                     {"spsarl_version", kVersion},
                     {"plan_hash", plan_hash(runs)},
                     {"run_count", static_cast<std::uint64_t>(runs.size())},
                     {"seeds", o.seeds},
                     {"ranks", ranks},
                     {"group_size", o.group_size},
                     {"created", utc_timestamp()},
                     {"updated", utc_timestamp()},
                     {"runs", std::move(list)}};
}

std::string text_of(const json::Value& o, const char* key) {
  const auto it = o.find(key);
  return it != o.end() && it->is_string() ? it->get<std::string>() : std::string();
}

// The part of a run that says which sweep it belongs to, apart from its seed: an extension may
// add seeds, never another config, variant or grid point.
std::string family_of(const std::string& config, const std::string& variant, const json::Value& grid) {
  std::string f = config + "\n" + variant;
  if (grid.is_object())
    for (const auto& [key, value] : grid.items())
      f += "\n" + key + "=" + (value.is_string() ? value.get<std::string>() : "?");
  return f;
}

// As the manifest holds it (a config path that is not UTF-8 reads back changed).
std::string family_of(const SweepRun& r) {
  json::Value grid = json::Value::object();
  for (const auto& [key, value] : r.grid) grid[json::as_written(key)] = json::as_written(value);
  return family_of(json::as_written(r.config.string()), json::as_written(r.variant), grid);
}

json::Value grid_of(const json::Value& entry) { return entry.value("grid", json::Value()); }

// Why `runs` is not the manifest's sweep with more seeds (empty: it is). Every old run must be
// planned again exactly (name, log, config hash, seed), and every new run must be another seed
// of one of the old runs' configs.
std::string extension_problem(const json::Value& old_runs, const std::vector<SweepRun>& runs) {
  std::map<std::string, const SweepRun*> by_name;
  std::set<std::string> families;
  for (const SweepRun& r : runs) by_name.emplace(r.name, &r);
  std::size_t missing = 0;
  std::string first_missing, changed;
  for (const json::Value& r : old_runs) {
    if (!r.is_object()) return "its run list is damaged";
    const std::string name = text_of(r, "name");
    families.insert(family_of(text_of(r, "config"), text_of(r, "variant"), grid_of(r)));
    const auto it = by_name.find(name);
    if (it == by_name.end()) {
      if (missing++ == 0) first_missing = name;
      continue;
    }
    const auto seed = r.find("seed");
    const bool same_seed =
        seed != r.end() && seed->is_number_unsigned() && seed->get<std::uint64_t>() == it->second->seed;
    if (changed.empty() && (text_of(r, "config_hash") != it->second->config_hash ||
                            text_of(r, "log") != it->second->out.filename().string() || !same_seed))
      changed = name;
  }
  if (missing > 0)
    return fmt::format(
        "{} of its runs (e.g. {}) are not in this plan; list every seed of that sweep again, plus the "
        "new ones",
        missing, first_missing);
  if (!changed.empty())
    return fmt::format("its run {} has another config now (a changed config file or --set)", changed);
  for (const SweepRun& r : runs)
    if (!families.count(family_of(r)))
      return fmt::format("run {} is not another seed of its configs (another --config, --variants or --grid value)",
                         r.name);
  return {};
}

// --extend: the manifest of the new plan, in its order, where every run of the old one keeps its
// entry (status, message, exit code, time) under its new index, and the extension is appended
// to "extensions" (a manifest without that list is one that was never extended).
json::Value extended_manifest(const SweepOptions& o, const std::vector<SweepRun>& runs, int ranks,
                              const json::Value& old) {
  std::map<std::string, const json::Value*> by_name;
  for (const json::Value& r : old.at("runs"))
    if (r.is_object()) by_name.emplace(text_of(r, "name"), &r);
  json::Value m = fresh_manifest(o, runs, ranks);
  for (json::Value& r : m.at("runs")) {
    const auto it = by_name.find(text_of(r, "name"));
    if (it == by_name.end()) continue;
    for (const char* key : {"status", "message", "exit_code", "updated"})
      if (const auto f = it->second->find(key); f != it->second->end()) r[key] = *f;
  }
  if (const auto created = old.find("created"); created != old.end()) m["created"] = *created;
  json::Value extensions = json::Value::array();
  if (const auto e = old.find("extensions"); e != old.end() && e->is_array()) extensions = *e;
  json::Value& record = extensions.emplace_back(json::Value::object());
  record["time"] = utc_timestamp();
  record["plan_hash_before"] = text_of(old, "plan_hash");
  record["run_count_before"] = static_cast<std::uint64_t>(by_name.size());
  record["seeds_before"] = text_of(old, "seeds");
  record["seeds"] = o.seeds;
  record["runs_added"] = static_cast<std::uint64_t>(runs.size() - by_name.size());
  record["command_line"] = o.command_line;
  m["extensions"] = std::move(extensions);
  return m;
}
}  // namespace

std::string plan_hash(const std::vector<SweepRun>& runs) {
  Fnv1a64 h;
  for (const SweepRun& r : runs)
    h.add(r.name)
        .add("\n")
        .add(r.out.filename().string())
        .add("\n")
        .add(r.config_hash)
        .add("\n")
        .add(std::to_string(r.seed))
        .add("\n");
  return fmt::format("{:016x}", h.value());
}

std::optional<std::string> manifest_problem(const SweepOptions& o, const std::vector<SweepRun>& runs) {
  const std::filesystem::path p = manifest_path(o.out_dir);
  std::error_code ec;
  if (!std::filesystem::exists(p, ec)) return std::nullopt;
  try {
    const json::Value m = read_manifest(p);
    const std::string theirs = text_of(m, "plan_hash"), ours = plan_hash(runs);
    if (theirs == ours) return std::nullopt;
    const std::string why = extension_problem(m.at("runs"), runs);
    if (o.extend && why.empty()) return std::nullopt;
    const std::string base =
        fmt::format("{} plans another sweep ({} runs, plan hash {}; this one: {} runs, plan hash {})", p.string(),
                    m.at("runs").size(), theirs, runs.size(), ours);
    if (o.extend)
      return fmt::format("{}, and --extend cannot add this one to it: {}; its logs and manifest are kept", base, why);
    if (why.empty() && runs.size() == m.at("runs").size())
      return fmt::format(
          "{}: the same runs in another order (--seeds); give them in that sweep's order, or pass "
          "--extend to accept this one",
          base);
    if (why.empty())
      return fmt::format(
          "{}: this one has all of its runs and {} more (more seeds); pass --extend to add them, its "
          "runs are kept as they are",
          base, runs.size() - m.at("runs").size());
    return fmt::format(
        "{}: its logs and manifest are kept; use another --out-dir, or repeat that sweep's options to "
        "resume it",
        base);
  } catch (const std::exception& e) {
    return fmt::format("{}; it is left as it is: move it away or use another --out-dir", e.what());
  }
}

std::size_t open_manifest(const SweepOptions& o, const std::vector<SweepRun>& runs, int ranks) {
  const std::filesystem::path p = manifest_path(o.out_dir);
  const ManifestLock lock(p);
  std::error_code ec;
  if (o.overwrite || !std::filesystem::exists(p, ec)) {
    replace_manifest(p, fresh_manifest(o, runs, ranks));
    return 0;
  }
  json::Value m = read_manifest(p);  // manifest_problem checked it is this plan, or one it extends
  if (text_of(m, "plan_hash") != plan_hash(runs)) m = extended_manifest(o, runs, ranks, m);
  std::size_t orphans = 0;
  for (json::Value& r : m.at("runs")) {
    if (!r.is_object() || text_of(r, "status") != "running") continue;
    ++orphans;
    r["status"] = "interrupted";
    r["message"] = "the sweep that ran it ended before the run did (killed, or out of time)";
    r["updated"] = utc_timestamp();
  }
  m["ranks"] = ranks;
  m["group_size"] = o.group_size;
  m["updated"] = utc_timestamp();
  replace_manifest(p, m);
  return orphans;
}

void update_manifest(const std::filesystem::path& out_dir, std::size_t index, const std::string& status,
                     const std::string& message, std::optional<int> exit_code) {
  const std::filesystem::path p = manifest_path(out_dir);
  const ManifestLock lock(p);
  json::Value m = read_manifest(p);
  json::Value& list = m.at("runs");
  if (index >= list.size() || !list[index].is_object()) fail(p, fmt::format("has no run {}", index));
  json::Value& r = list[index];
  r["status"] = status;
  r["message"] = message;
  r["exit_code"] = exit_code ? json::Value(*exit_code) : json::Value(nullptr);
  r["updated"] = utc_timestamp();
  m["updated"] = r["updated"];
  replace_manifest(p, m);
}

}  // namespace spsarl::run::detail
