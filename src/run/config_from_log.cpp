// A run's config rebuilt from its log (the reading itself is io::read_run_info's).
#include "spsarl/run/config_from_log.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "spsarl/runlog/run_log.hpp"

namespace spsarl::run {
namespace {

// Keys added after logs were first written whose default is not what the older build did: a log
// without such a key ran with the value here, so a re-created run must too (not the new default).
constexpr std::pair<std::string_view, std::string_view> kBehaviourBeforeKey[] = {
    {"spsa.plateau_patience", "0"},  // before the plateau escape (METHOD.md#plateau-escape), plain SPSA
};

// The log's resolved keys with the keys it predates added, or nothing when it has them all.
std::optional<config::Resolved> with_older_behaviour(const config::Resolved& logged) {
  config::Resolved out = logged;
  for (const auto& entry : kBehaviourBeforeKey) {
    // Not a structured binding: clang before 16 cannot capture one in a lambda.
    const std::string_view key = entry.first;
    const bool has = std::any_of(logged.begin(), logged.end(), [&](const auto& kv) { return kv.first == key; });
    if (!has) out.emplace_back(std::string(key), std::string(entry.second));
  }
  if (out.size() == logged.size()) return std::nullopt;
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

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
    throw std::runtime_error(
        fmt::format("run log {} holds run '{}', not '{}' (--run)", path.string(), info.name, *run_name));
  // Logs before config_resolved_toml hold the same values as key=value text in config/.
  const bool legacy = info.config_resolved_toml.empty();
  const std::optional<config::Resolved> older = with_older_behaviour(info.resolved);
  const std::string text = older    ? config::resolved_toml(*older)
                           : legacy ? config::resolved_toml(info.resolved)
                                    : info.config_resolved_toml;
  const std::string source =
      fmt::format("config of run '{}' in {}{}", info.name, path.string(), legacy ? " (its config/ group)" : "");
  config::Config c = config::parse_config(text, source);
  // Every key the log records must come back with its logged value (a key added after the log
  // was written takes its default; one this build does not know was refused by resolved_toml).
  const config::Resolved now_list = c.resolved();
  const std::map<std::string, std::string> now(now_list.begin(), now_list.end());
  std::vector<std::string> changed;
  for (const auto& [key, logged] : info.resolved)
    if (const auto it = now.find(key); it != now.end() && it->second != logged)
      changed.push_back(fmt::format("{}: {} -> {}", key, logged, it->second));
  if (!changed.empty())
    throw std::runtime_error(
        fmt::format("{}: this build reads it back differently: {}", source, fmt::join(changed, "; ")));
  if (!overrides.empty()) c = config::parse_config(text, source, overrides, override_names);
  c.original_text = info.config_toml;
  return c;
}

}  // namespace spsarl::run
