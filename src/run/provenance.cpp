// Provenance of a session: build identity, command line, host and start time.
#include "spsarl/run/provenance.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <climits>
#include <cstring>
#include <ctime>

#include "spsarl/build_info.hpp"

namespace spsarl::run {

std::string shell_quote(std::string_view word) {
  constexpr std::string_view kSafe = "_@%+=:,./-";
  const bool safe = !word.empty() && std::all_of(word.begin(), word.end(), [&](char ch) {
    return std::isalnum(static_cast<unsigned char>(ch)) != 0 || kSafe.find(ch) != std::string_view::npos;
  });
  if (safe) return std::string(word);
  std::string out = "'";
  for (const char ch : word) out += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return out + "'";
}

std::string command_line(int argc, const char* const* argv) {
  std::string out;
  for (int i = 0; i < argc; ++i) {
    if (i > 0) out += ' ';
    out += shell_quote(argv[i] == nullptr ? "" : argv[i]);
  }
  return out;
}

std::string utc_now_iso8601() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  std::array<char, 32> buf{};
  std::strftime(buf.data(), buf.size(), "%Y-%m-%dT%H:%M:%SZ", &utc);
  return buf.data();
}

io::SessionInfo current_session(const std::string& command, std::int64_t ranks, std::int64_t first_iteration) {
  const BuildInfo& b = build_info();
  io::SessionInfo s;
  s.spsarl_version = b.version;
  s.git_commit = b.git_commit;
  s.git_describe = b.git_describe;
  s.build_type = b.build_type;
  s.compiler = b.compiler;
  s.command_line = command;
  std::array<char, HOST_NAME_MAX + 1> host{};
  s.host = ::gethostname(host.data(), host.size() - 1) == 0 ? host.data() : "unknown";
  s.start_time_utc = utc_now_iso8601();
  s.ranks = ranks;
  s.first_iteration = first_iteration;
  return s;
}

}  // namespace spsarl::run
