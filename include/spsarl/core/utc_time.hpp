// The current time as ISO 8601 UTC ("2030-01-01T10:00:00Z"): what the sweep manifest and the lock
// files record. POSIX (gmtime_r) only.
#pragma once

#include <ctime>
#include <string>

namespace spsarl {

inline std::string utc_timestamp() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace spsarl
