// Best-effort terminal output and safe standard descriptors.
#include "app/console.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>

namespace spsarl::app::console {
namespace {

// Which of 0, 1, 2 were closed when the command started (and now point at /dev/null).
std::array<bool, 3> closed_at_start{};
// errno of the last failed write_result (SIGPIPE is ignored until a run writes files, so a
// closed pipe shows up here as EPIPE: src/run/signals.cpp).
int last_result_errno = 0;

}  // namespace

void make_standard_fds_safe() noexcept {
  for (int fd = 0; fd <= 2; ++fd) {
    if (::fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    closed_at_start[static_cast<std::size_t>(fd)] = true;
    // open() returns the lowest free descriptor, which is `fd` here because 0..fd-1 are open.
    const int got = ::open("/dev/null", fd == 0 ? O_RDONLY : O_WRONLY);
    if (got >= 0 && got != fd) {
      (void)::dup2(got, fd);
      ::close(got);
    }
  }
}

void write(std::FILE* stream, std::string_view text) noexcept { (void)write_result(stream, text); }

bool write_result(std::FILE* stream, std::string_view text) noexcept {
  if (stream == nullptr) return false;
  // A result written to the /dev/null that stands in for a closed descriptor is lost.
  const int fd = ::fileno(stream);
  if (fd >= 0 && fd <= 2 && closed_at_start[static_cast<std::size_t>(fd)]) return false;
  errno = 0;
  const bool ok = std::fwrite(text.data(), 1, text.size(), stream) == text.size() && std::fflush(stream) == 0 &&
                  std::ferror(stream) == 0;
  if (!ok) last_result_errno = errno;
  std::clearerr(stream);  // a later line may succeed (e.g. the disk has room again)
  return ok;
}

std::string_view undelivered_reason() noexcept {
  return last_result_errno == EPIPE ? ": stdout was closed by its reader (broken pipe)" : "";
}

}  // namespace spsarl::app::console
