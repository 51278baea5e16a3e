// The command's terminal output, best effort: a closed, full or broken stdout/stderr never
// stops a run or changes its result. A run's outcome is in its log and exit code; what is
// printed only describes it.
#pragma once

#include <fmt/format.h>

#include <cstdio>
#include <string_view>

namespace spsarl::app::console {

/// Reopens any of the descriptors 0, 1, 2 that is closed onto /dev/null, so that no file the
/// command opens later (a run log!) can become descriptor 2 and receive its messages, and
/// remembers which were closed (write_result fails on them).
void make_standard_fds_safe() noexcept;

/// Writes `text` to `stream` and flushes; errors (EPIPE, ENOSPC, EBADF) are ignored.
void write(std::FILE* stream, std::string_view text) noexcept;

/// Like write, for output that is itself the command's result (`evaluate`, `config-keys`): false
/// if any of `text` did not reach the stream, or the stream's descriptor was closed when the
/// command started, so the command can fail instead of losing it.
[[nodiscard]] bool write_result(std::FILE* stream, std::string_view text) noexcept;

/// Why the last failed write_result did not deliver its text, as a clause for the error message:
/// ": stdout was closed by its reader (broken pipe)" (EPIPE: `| head`, `| true`), or "" (a full
/// disk, a closed descriptor: the message already says it could not be written).
[[nodiscard]] std::string_view undelivered_reason() noexcept;

template <class... Args>
void out(fmt::format_string<Args...> format, Args&&... args) noexcept {
  try {
    write(stdout, fmt::format(format, std::forward<Args>(args)...));
  } catch (...) {  // formatting can only fail for lack of memory: drop the line
  }
}

template <class... Args>
void err(fmt::format_string<Args...> format, Args&&... args) noexcept {
  try {
    write(stderr, fmt::format(format, std::forward<Args>(args)...));
  } catch (...) {
  }
}

}  // namespace spsarl::app::console
