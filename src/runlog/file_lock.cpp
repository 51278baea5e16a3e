// flock probes of run logs, and the directory fsync of an atomic replace.
#include "file_lock.hpp"

#include <fcntl.h>
#include <stdio.h>  // renameat2, RENAME_NOREPLACE (glibc 2.28+)
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "spsarl/runlog/run_log.hpp"

namespace spsarl::io::detail {

ExclusiveFileLock::ExclusiveFileLock(const std::filesystem::path& path) {
  fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    if (errno == ENOENT) return;  // nothing to protect
    throw RunLogError(path, std::string("cannot open: ") + std::strerror(errno));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    ::close(fd_);
    fd_ = -1;
    if (e == EWOULDBLOCK)
      throw RunLogBusyError(path,
                            "is open in another process (a running spsarl, or a reader such as h5py): close it "
                            "or choose another --out; nothing was changed");
    throw RunLogError(path, std::string("cannot lock: ") + std::strerror(e));
  }
}

ExclusiveFileLock::~ExclusiveFileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing releases the lock
}

void require_not_open_elsewhere(const std::filesystem::path& path) { ExclusiveFileLock probe(path); }

int move_no_clobber(const std::filesystem::path& tmp, const std::filesystem::path& path) noexcept {
  if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, path.c_str(), RENAME_NOREPLACE) == 0) return 0;
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) return errno;
  // No RENAME_NOREPLACE here (NFS, for one): link() fails on an existing name just the same.
  if (::link(tmp.c_str(), path.c_str()) != 0) return errno;
  (void)::unlink(tmp.c_str());
  return 0;
}

void sync_parent_directory(const std::filesystem::path& path) noexcept {
  const std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  (void)::fsync(fd);
  ::close(fd);
}

}  // namespace spsarl::io::detail
