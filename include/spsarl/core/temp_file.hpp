// Temporary files beside their target (a checkpoint's `.tmp`, a log's or an evaluation file's
// `.new.<pid>`, a sweep manifest's `.tmp`): the one way spsarl creates them. Opening such a name
// with O_CREAT|O_TRUNC would follow a symbolic link planted (or left) there and overwrite the file
// it points to; these helpers never open an existing entry. POSIX only, no other dependency.
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <string_view>

namespace spsarl {

/// Creates the new file `tmp` (a temporary name beside its target) for writing and returns its
/// descriptor, or -errno. An entry already at `tmp` is a leftover of a killed earlier attempt (or a
/// planted link): a regular file or a symbolic link there is unlinked (which never touches a
/// link's target), anything else (a directory, a FIFO, a device) is refused with -EEXIST. The file
/// is then created with O_CREAT|O_EXCL|O_NOFOLLOW: a link that appears in between makes the call
/// fail with -EEXIST, it is never followed.
[[nodiscard]] int create_temp_file(const std::filesystem::path& tmp, mode_t mode = 0644) noexcept;

/// `<target><tag><pid of this process>`, e.g. `ev.h5.new.4711`: a name no other live process
/// writes to.
[[nodiscard]] std::filesystem::path pid_temp_path(const std::filesystem::path& target, std::string_view tag);

/// Removes the leftovers `<target><tag><PID>` of earlier processes killed before they could remove
/// them (kill -9, the OOM killer): those whose PID is not alive, or is alive but not an spsarl
/// process (its /proc/PID/comm differs from this process's and from "spsarl": the PID was reused).
/// A live spsarl's temporary file is never touched, and neither is anything but a regular file or
/// a symbolic link. Best effort: errors are ignored. Returns how many were removed.
int remove_stale_pid_temps(const std::filesystem::path& target, std::string_view tag) noexcept;

/// Whether PID is a live spsarl process on this host: it exists, and its /proc/PID/comm is
/// "spsarl" or this program's own name (else the PID was reused by another program). Without
/// /proc, any live PID counts as one.
[[nodiscard]] bool is_live_spsarl(long pid) noexcept;

}  // namespace spsarl
