// A run log read back generically, every dataset and attribute as it is stored, for exports
// (`spsarl export --csv`) that must not miss what read_run has no field for.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace spsarl::io {

/// One 1-D dataset of the log, whole.
struct LogDataset {
  std::string path;  ///< inside the file, e.g. "/runs/<name>/iterations/eval_return"
  std::variant<std::vector<double>, std::vector<std::int64_t>, std::vector<std::string>> values;
};

/// A scalar attribute (the only kind a run log has); another kind is described as text.
using LogAttribute = std::variant<std::int64_t, std::uint64_t, double, std::string>;

/// The attributes of one object (group or dataset) of the log.
struct LogObject {
  std::string path;  ///< "/", "/runs/<name>", "/runs/<name>/iterations/eval_return", ...
  std::map<std::string, LogAttribute> attributes;
};

struct LogTables {
  std::string run;                   ///< the run's name (/runs/<name>)
  std::vector<LogDataset> datasets;  ///< in name order
  std::vector<LogObject> objects;    ///< "/" first, then in name order
  std::vector<std::string> skipped;  ///< datasets not exported (not 1-D, or of another type), with why
};

/// Reads the log at `path` (read only). The log is first read as read_run does, so a missing,
/// damaged or foreign file throws the same RunLogError with the same message.
LogTables read_log_tables(const std::filesystem::path& path);

}  // namespace spsarl::io
