// TEMPORARY loader of a run log's config, until the one of branch `selflogs` is merged.
#include "evaluate_internal.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace spsarl::run::detail {

config::Config config_from_log(const io::RunContents& log, const std::filesystem::path& path,
                               const std::vector<std::string>& sets) {
  std::vector<std::string> overrides, names;
  for (const auto& [key, value] : log.info.resolved) {
    if (key == "env.max_episode_steps" && value == "default") continue;
    overrides.push_back(key + "=" + value);
    names.push_back("the log's /config " + key);
  }
  const std::string source = "config of run log " + path.string();
  const config::Config as_trained = config::parse_config(log.info.config_toml, source, overrides, names);
  if (as_trained.hash() != log.info.config_hash)
    throw std::runtime_error(fmt::format("{}: the config rebuilt from it has hash {}, the log says {}", path.string(),
                                         as_trained.hash(), log.info.config_hash));
  for (const std::string& s : sets) overrides.push_back(s), names.push_back("--set " + s);
  return config::parse_config(log.info.config_toml, source, overrides, names);
}

}  // namespace spsarl::run::detail
