// Temporary files created without following symbolic links, and the clean-up of those left by
// killed processes (spsarl/core/temp_file.hpp).
#include "spsarl/core/temp_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <fstream>
#include <string>
#include <system_error>

namespace spsarl {

int create_temp_file(const std::filesystem::path& tmp, mode_t mode) noexcept {
  struct stat st {};
  if (::lstat(tmp.c_str(), &st) == 0) {
    if (!S_ISREG(st.st_mode) && !S_ISLNK(st.st_mode)) return -EEXIST;
    if (::unlink(tmp.c_str()) != 0 && errno != ENOENT) return -errno;
  }
  // O_EXCL with O_CREAT fails on any existing name, a symbolic link included (it is not followed);
  // O_NOFOLLOW says so explicitly.
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
  return fd >= 0 ? fd : -errno;
}

std::filesystem::path pid_temp_path(const std::filesystem::path& target, std::string_view tag) {
  std::filesystem::path p = target;
  p += std::string(tag) + std::to_string(::getpid());
  return p;
}

namespace {

std::string comm_of(const std::string& pid) {
  std::ifstream in("/proc/" + pid + "/comm");
  std::string name;
  std::getline(in, name);
  return name;
}

}  // namespace

bool is_live_spsarl(long pid) noexcept try {
  if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
  std::error_code ec;
  if (!std::filesystem::is_directory("/proc/self", ec)) return true;
  const std::string comm = comm_of(std::to_string(pid));
  // An unreadable comm of a PID that still exists: assume the worst (keep its file).
  if (comm.empty()) return std::filesystem::exists("/proc/" + std::to_string(pid), ec);
  return comm == "spsarl" || comm == comm_of("self");
} catch (...) {
  return true;  // cannot tell: assume the worst (keep what it may own)
}

int remove_stale_pid_temps(const std::filesystem::path& target, std::string_view tag) noexcept {
  try {
    const std::filesystem::path dir = target.parent_path().empty() ? "." : target.parent_path();
    const std::string prefix = target.filename().string() + std::string(tag);
    const long self = static_cast<long>(::getpid());
    int removed = 0;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
      const std::string_view digits = std::string_view(name).substr(prefix.size());
      long pid = 0;
      const auto [end, err] = std::from_chars(digits.data(), digits.data() + digits.size(), pid);
      if (err != std::errc{} || end != digits.data() + digits.size() || pid <= 0) continue;
      if (pid == self || is_live_spsarl(pid)) continue;
      const auto type = entry.symlink_status(ec).type();
      if (ec || (type != std::filesystem::file_type::regular && type != std::filesystem::file_type::symlink)) continue;
      if (std::filesystem::remove(entry.path(), ec)) ++removed;
    }
    return removed;
  } catch (...) {
    return 0;  // best effort: a leftover that stays costs disk space, never data
  }
}

}  // namespace spsarl
