// spsarl's own lock on a file it writes (spsarl/core/owner_lock.hpp).
#include "spsarl/core/owner_lock.hpp"
#include "spsarl/core/utc_time.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace spsarl {
namespace {

constexpr std::string_view kHeader = "spsarl-lock 1\n";

std::string env_or_empty(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr ? v : "";
}

std::string host_name() {
  char buf[256] = {};
  if (::gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// Field `n` (3 or later) of /proc/PID/stat; empty without /proc. The comm field (2) may hold
// spaces and parentheses, so the fields are counted after its last ')'.
std::string stat_field(const std::string& pid, int n) {
  std::ifstream in("/proc/" + pid + "/stat");
  std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t close = stat.rfind(')');
  if (close == std::string::npos) return "";
  std::istringstream fields(stat.substr(close + 1));
  std::string f;
  for (int i = 3; i <= n && fields >> f; ++i)
    if (i == n) return f;
  return "";
}

// The start time in clock ticks since boot (field 22): with the pid, it names one process.
std::string start_ticks_of(const std::string& pid) { return stat_field(pid, 22); }

std::string format_owner(const LockOwner& o) {
  std::string s(kHeader);
  s += "host=" + o.host + "\npid=" + std::to_string(o.pid) + "\nstart_ticks=" + o.start_ticks +
       "\nslurm_job=" + o.slurm_job + "\nslurm_restart=" + o.slurm_restart + "\nsince=" + o.since + "\n";
  return s;
}

LockOwner this_process() {
  return {.host = host_name(), .pid = static_cast<long>(::getpid()), .start_ticks = start_ticks_of("self"),
          .slurm_job = env_or_empty("SLURM_JOB_ID"), .slurm_restart = env_or_empty("SLURM_RESTART_COUNT"),
          .since = utc_timestamp()};
}

// The lock file's text, or nullopt if it is gone. Never follows a symbolic link.
std::optional<std::string> read_text(const std::filesystem::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return std::nullopt;
  std::string text;
  char buf[512];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) > 0 && text.size() < 4096;) text.append(buf, static_cast<std::size_t>(n));
  ::close(fd);
  return text;
}

// Whether the owner may still be writing. Only what can be checked counts as gone.
bool owner_alive(const LockOwner& o, const LockOwner& me) {
  if (o.host == me.host) {
    if (o.pid <= 0) return false;
    if (::kill(static_cast<pid_t>(o.pid), 0) != 0 && errno == ESRCH) return false;
    const std::string pid = std::to_string(o.pid);
    if (const std::string state = stat_field(pid, 3); state == "Z" || state == "X") return false;  // exited, not yet reaped
    const std::string now = start_ticks_of(pid);
    return now.empty() || o.start_ticks.empty() || now == o.start_ticks;  // else the pid was reused
  }
  // SLURM ends every process of a launch before it requeues the job, so an earlier launch of our
  // own job (a requeue onto another node) is gone.
  if (!o.slurm_job.empty() && o.slurm_job == me.slurm_job && o.slurm_restart != me.slurm_restart) return false;
  return true;
}

// Writes the whole text and syncs it; 0 or errno.
int write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno;
    }
    done += static_cast<std::size_t>(n);
  }
  return ::fsync(fd) == 0 ? 0 : errno;
}

std::string busy_message(std::string_view what, const std::filesystem::path& target, const std::filesystem::path& lock,
                         const LockOwner& o, const LockOwner& me) {
  std::string where = o.host == me.host ? "on this host" : "on host " + o.host;
  return std::string(what) + " " + target.string() + " is being written by another spsarl (pid " +
         std::to_string(o.pid) + " " + where + ", since " + o.since + "; lock file " + lock.string() +
         "). Wait for it to end or choose another path; if that process is gone (a crashed node), remove " +
         lock.string() + ". Nothing was changed";
}

// The lock is the first file a run creates, so its failure speaks for the target's directory.
std::string cannot_create(std::string_view what, const std::filesystem::path& target, const std::filesystem::path& lock,
                          int e) {
  std::string why = std::strerror(e);
  if (e == EROFS) why = "it is on a read-only file system (EROFS); remount it read-write or work elsewhere";
  if (e == EACCES) why = "permission denied (EACCES; see the directory's mode and owner)";
  return std::string(what) + " " + target.string() + ": cannot create file (its lock file " + lock.string() +
         "): " + why + "; nothing was changed";
}

}  // namespace

std::optional<LockOwner> parse_lock(std::string_view text) {
  if (text.substr(0, kHeader.size()) != kHeader) return std::nullopt;
  LockOwner o;
  std::istringstream in{std::string(text.substr(kHeader.size()))};
  bool have_host = false, have_pid = false;
  for (std::string line; std::getline(in, line);) {
    const std::size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
    if (key == "host") o.host = value, have_host = true;
    else if (key == "pid") {
      char* end = nullptr;
      o.pid = std::strtol(value.c_str(), &end, 10);
      have_pid = end != value.c_str() && *end == '\0';
    } else if (key == "start_ticks") o.start_ticks = value;
    else if (key == "slurm_job") o.slurm_job = value;
    else if (key == "slurm_restart") o.slurm_restart = value;
    else if (key == "since") o.since = value;
  }
  if (!have_host || !have_pid) return std::nullopt;
  return o;
}

std::filesystem::path OwnerLock::lock_path(const std::filesystem::path& target) {
  std::filesystem::path p = target;
  p += ".lock";
  return p;
}

OwnerLock::OwnerLock(std::filesystem::path path, std::string contents)
    : path_(std::move(path)), contents_(std::move(contents)) {}

OwnerLock::OwnerLock(OwnerLock&& other) noexcept
    : path_(std::move(other.path_)), contents_(std::move(other.contents_)) {
  other.path_.clear();
}

OwnerLock::~OwnerLock() {
  if (path_.empty()) return;
  try {
    if (read_text(path_) == contents_) (void)::unlink(path_.c_str());
  } catch (...) {
  }
}

OwnerLock OwnerLock::acquire(const std::filesystem::path& target, std::string_view what, std::string* note) {
  const std::filesystem::path lock = lock_path(target);
  const LockOwner me = this_process();
  const std::string mine = format_owner(me);
  for (int attempt = 0; attempt < 50; ++attempt) {
    const int fd = ::open(lock.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const int e = write_all(fd, mine);
      ::close(fd);
      if (e == 0) return OwnerLock(lock, mine);
      (void)::unlink(lock.c_str());
      throw std::runtime_error(cannot_create(what, target, lock, e));
    }
    if (errno != EEXIST) throw std::runtime_error(cannot_create(what, target, lock, errno));
    const std::optional<std::string> seen = read_text(lock);
    if (!seen) continue;  // its owner just removed it
    const std::optional<LockOwner> owner = parse_lock(*seen);
    if (!owner) {
      // A lock being written right now (created, not yet filled): give its owner a moment. One
      // that stays unreadable was left by a process killed between the two steps.
      if (attempt < 40) {
        std::this_thread::sleep_for(std::chrono::milliseconds(25));
        continue;
      }
    } else if (owner_alive(*owner, me)) {
      throw std::runtime_error(busy_message(what, target, lock, *owner, me));
    }
    // Stale: move it aside under a name of our own, and check that what moved is what was judged
    // (a racing process may have taken the lock over in between; then give it back).
    std::filesystem::path aside = lock;
    aside += ".stale." + std::to_string(me.pid);
    if (::rename(lock.c_str(), aside.c_str()) != 0) continue;
    if (read_text(aside) != seen) {
      (void)::link(aside.c_str(), lock.c_str());
      (void)::unlink(aside.c_str());
      continue;
    }
    (void)::unlink(aside.c_str());
    if (note != nullptr)
      *note = owner ? "removed the stale lock of pid " + std::to_string(owner->pid) + " on " + owner->host +
                          " (since " + owner->since + "; that process is gone)"
                    : "removed an unreadable lock file " + lock.string();
  }
  throw std::runtime_error("cannot take the lock file " + lock.string() + ": it keeps changing (another spsarl "
                           "starting on " + target.string() + "?)");
}

}  // namespace spsarl
