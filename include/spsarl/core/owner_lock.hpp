// Who is writing a file: spsarl's own lock, independent of HDF5's. HDF5 locks a file it has
// open with flock(2), but clusters whose Lustre or NFS mounts do not support flock set
// HDF5_USE_FILE_LOCKING=FALSE, and then nothing stopped a `train --overwrite` or a second
// `--resume` from writing a log that a running train was writing. The owner lock is a file
// `<target>.lock` beside the target, created with O_CREAT|O_EXCL (atomic on local file systems,
// NFSv3+ and Lustre alike), holding the host, pid and start time of its owner. POSIX only.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace spsarl {

/// What a lock file says of its owner.
struct LockOwner {
  std::string host;
  long pid = 0;
  std::string start_ticks;  ///< the owner's start time (field 22 of /proc/PID/stat): tells a reused pid
  std::string slurm_job;    ///< SLURM_JOB_ID and SLURM_RESTART_COUNT of the owner, empty outside SLURM
  std::string slurm_restart;
  std::string since;        ///< UTC time the lock was taken
};

/// Held while the process writes `target`; removed by the destructor (only if it is still this
/// process's lock file). A lock whose owner is gone is taken over: on the same host, an owner
/// whose pid is dead or now belongs to a process started at another time; under SLURM, an
/// owner from an earlier launch of the same job (a requeued job's earlier launch has ended).
/// An owner on another host cannot be checked, so its lock is refused with its details.
class OwnerLock {
 public:
  /// Takes the lock of `target` or throws std::runtime_error naming the owner (`what` names the
  /// target in the message: "run log", "sweep directory"). `note` receives a line when a stale
  /// lock was taken over.
  static OwnerLock acquire(const std::filesystem::path& target, std::string_view what,
                           std::string* note = nullptr);
  OwnerLock(OwnerLock&& other) noexcept;
  OwnerLock& operator=(OwnerLock&&) = delete;
  OwnerLock(const OwnerLock&) = delete;
  OwnerLock& operator=(const OwnerLock&) = delete;
  ~OwnerLock();

  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  /// `<target>.lock`.
  [[nodiscard]] static std::filesystem::path lock_path(const std::filesystem::path& target);

 private:
  OwnerLock(std::filesystem::path path, std::string contents);
  std::filesystem::path path_;
  std::string contents_;  // what this process wrote: the lock is removed only if it still says so
};

/// Parses a lock file's text; nullopt if it is not one.
[[nodiscard]] std::optional<LockOwner> parse_lock(std::string_view text);

}  // namespace spsarl
