// The provenance a run log records for each session: which build ran it (spsarl/build_info.hpp),
// the command line, the host, the UTC start time and the rank count.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "spsarl/runlog/run_log.hpp"

namespace spsarl::run {

/// `word` as one POSIX shell word: unchanged if it holds only safe characters, else in single
/// quotes (a ' inside as '\'').
std::string shell_quote(std::string_view word);

/// argv as a command a shell runs again: each argument shell_quote()d, joined by spaces.
std::string command_line(int argc, const char* const* argv);

/// The current UTC time in ISO 8601 with seconds, e.g. "2026-12-16T09:55:42Z".
std::string utc_now_iso8601();

/// This process's session: the build, `command` (TrainOptions::command_line), the host name,
/// the time now, `ranks` processes, starting at `first_iteration`.
io::SessionInfo current_session(const std::string& command, std::int64_t ranks, std::int64_t first_iteration);

}  // namespace spsarl::run
