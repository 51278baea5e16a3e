// Command-line errors in spsarl's voice (see cli_errors.hpp).
#include "app/cli_errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

#include "spsarl/config/config.hpp"

namespace spsarl::app {
namespace {

bool is_option(const std::string& a) { return a.size() > 1 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9'); }

// The first argument that looks like an option but is none of the command's, as name and value.
std::optional<std::pair<std::string, std::string>> unknown_option(const CommandLineError& e) {
  for (std::size_t i = 0; i < e.args.size(); ++i) {
    const std::string& a = e.args[i];
    if (a == "--") break;
    if (!is_option(a)) continue;
    const std::size_t eq = a.find('=');
    const std::string name = a.substr(0, eq);
    if (std::find(e.options.begin(), e.options.end(), name) != e.options.end()) continue;
    std::string value;
    if (eq != std::string::npos)
      value = a.substr(eq + 1);
    else if (i + 1 < e.args.size() && !is_option(e.args[i + 1]))
      value = e.args[i + 1];
    return std::pair{name, value};
  }
  return std::nullopt;
}

std::string hint(const CommandLineError& e, const std::string& prefix) {
  const std::string help = fmt::format("see `{} --help` for its options", prefix);
  const auto unknown = unknown_option(e);
  if (!unknown) return help;
  const auto& [name, value] = *unknown;
  // --iterations or --max-episode-steps: the leaf of a config key, which --set sets.
  const std::size_t start = name.find_first_not_of('-');
  std::string leaf = start == std::string::npos ? std::string() : name.substr(start);
  std::replace(leaf.begin(), leaf.end(), '-', '_');
  std::vector<std::string> sets;
  for (const std::string& key : e.set_keys)
    if (!leaf.empty() && key.substr(key.rfind('.') + 1) == leaf)
      sets.push_back(fmt::format("--set {}={}", key, value.empty() ? "VALUE" : value));
  if (sets.size() == 1) return fmt::format("{} is not an option; for the config key, use {}", name, sets.front());
  if (!sets.empty()) {
    std::string list;
    for (const auto& s : sets) list += (list.empty() ? "" : " or ") + s;
    return fmt::format("{} is not an option; for a config key, use {}", name, list);
  }
  std::vector<std::string> long_options;
  for (const auto& o : e.options)
    if (o.rfind("--", 0) == 0) long_options.push_back(o);
  if (const auto best = config::closest_name(name, long_options))
    return fmt::format("{} is not an option: did you mean {}? ({})", name, *best, help);
  return fmt::format("{} is not an option; {}", name, help);
}

}  // namespace

std::string explain(const CommandLineError& e) {
  const std::string prefix = e.command.empty() ? "spsarl" : "spsarl " + e.command;
  std::string message = e.message;
  while (!message.empty() && message.back() == '\n') message.pop_back();
  return fmt::format("{}: error: {}\n{}: hint: {}\n", prefix, message, prefix, hint(e, prefix));
}

}  // namespace spsarl::app
