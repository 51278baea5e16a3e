// A run's config rebuilt from its log (the reading itself is io::read_run_info's).
#include "spsarl/run/config_from_log.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <stdexcept>

#include "spsarl/io/run_log.hpp"

namespace spsarl::run {

bool is_run_log(const std::filesystem::path& path) {
  std::error_code ec;
  // Only a regular file is opened: a FIFO given as --config must not block the check.
  return std::filesystem::is_regular_file(path, ec) && io::has_hdf5_signature(path);
}

config::Config config_from_log(const std::filesystem::path& path, const std::optional<std::string>& run_name,
                               const std::vector<std::string>& overrides,
                               const std::vector<std::string>& override_names) {
  const io::RunInfo info = io::read_run_info(path);
  if (run_name && *run_name != info.name)
    throw std::runtime_error(fmt::format("run log {} holds run '{}', not '{}' (--run)", path.string(), info.name,
                                         *run_name));
  // Logs before config_resolved_toml hold the same values as key=value text in config/.
  const bool legacy = info.config_resolved_toml.empty();
  const std::string text = legacy ? config::resolved_toml(info.resolved) : info.config_resolved_toml;
  const std::string source =
      fmt::format("config of run '{}' in {}{}", info.name, path.string(), legacy ? " (its config/ group)" : "");
  config::Config c = config::parse_config(text, source);
  // Every key the log records must come back with its logged value; a key it lacks (added
  // after the log was written) takes its default.
  std::vector<std::string> changed;
  const config::Resolved now = c.resolved();
  for (const std::string& d : config::diff_resolved(info.resolved, now))
    if (d.find("(not in the checkpoint)") == std::string::npos) changed.push_back(d);
  if (!changed.empty())
    throw std::runtime_error(fmt::format("{}: this build reads it back differently: {}", source, fmt::join(changed, "; ")));
  if (!overrides.empty()) c = config::parse_config(text, source, overrides, override_names);
  c.original_text = info.config_toml;
  return c;
}

}  // namespace spsarl::run
