// Whether another process has a file open through HDF5 (private to src/runlog). HDF5 1.10 takes
// a flock(2) on every file it opens: shared for readers (h5py, HDFView), exclusive for writers
// (a running spsarl). Probing that lock before touching a log turns "emptied by --overwrite,
// then refused" into a refusal that changes nothing.
#pragma once

#include <filesystem>

namespace spsarl::io::detail {

/// An exclusive flock on an existing file, held until destruction (or none if the file does
/// not exist). Throws RunLogBusyError if another process holds a lock on it.
class ExclusiveFileLock {
 public:
  explicit ExclusiveFileLock(const std::filesystem::path& path);
  ~ExclusiveFileLock();
  ExclusiveFileLock(const ExclusiveFileLock&) = delete;
  ExclusiveFileLock& operator=(const ExclusiveFileLock&) = delete;

 private:
  int fd_ = -1;
};

/// Throws RunLogBusyError if another process has `path` open through HDF5 (probe only).
void require_not_open_elsewhere(const std::filesystem::path& path);

/// Moves the finished file `tmp` to `path` unless `path` exists (never clobbering a file that
/// appeared since the caller's check): renameat2(RENAME_NOREPLACE), or link + unlink where the
/// file system has no such rename. Returns 0, or the errno (EEXIST: `path` exists; `tmp` is
/// then left for the caller to remove).
int move_no_clobber(const std::filesystem::path& tmp, const std::filesystem::path& path) noexcept;

/// fsync of the directory holding `path`, so a rename in it survives a power loss (best effort).
void sync_parent_directory(const std::filesystem::path& path) noexcept;

}  // namespace spsarl::io::detail
