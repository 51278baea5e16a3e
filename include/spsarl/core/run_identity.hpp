// What identifies a run, shared by its checkpoints (src/checkpoint) and its log (src/runlog):
// filled once by the run layer, so the two records can never disagree on a field.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace spsarl::io {

struct RunIdentity {
  std::string name;                           ///< run name and log group, e.g. "acrobot_stochastic-all-seed3"
  std::string spsarl_version;                 ///< version of the spsarl that wrote it (empty in a RunInfo: this one's)
  std::string config_toml;                    ///< the config file's full text
  std::vector<std::string> config_overrides;  ///< the --set assignments applied to it, in order
  std::string config_hash;                    ///< Config::hash() of the resolved config when the run started
  std::vector<std::pair<std::string, std::string>> resolved;  ///< Config::resolved()
  std::uint64_t seed = 0;
  std::string method;   ///< "spsa", "q", "sarsa" or "actor_critic"
  std::string variant;  ///< "all", "output", "alternating", or "" for a baseline
};

}  // namespace spsarl::io
