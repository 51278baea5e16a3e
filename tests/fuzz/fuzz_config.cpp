// libFuzzer target: the TOML config loader with --set overrides (config::parse_config).
//
// Input: a config file's text; if a line is exactly `# --set`, every line after it is one
// --set assignment (the marker is a TOML comment, so a plain config is a valid input). The
// loader must either return a Config or throw ConfigError; anything else escaping (another
// exception, a crash, a sanitizer report) is a bug.
#include <cstddef>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "spsarl/config/config.hpp"

namespace {
constexpr std::string_view kMarker = "\n# --set\n";

void split_input(std::string_view in, std::string& toml, std::vector<std::string>& overrides) {
  const std::size_t m = in.find(kMarker);
  toml.assign(in.substr(0, m == std::string_view::npos ? in.size() : m + 1));
  if (m == std::string_view::npos) return;
  std::string_view rest = in.substr(m + kMarker.size());
  while (!rest.empty()) {
    const std::size_t nl = rest.find('\n');
    overrides.emplace_back(rest.substr(0, nl));
    if (nl == std::string_view::npos) break;
    rest.remove_prefix(nl + 1);
  }
}
}  // namespace

// SPSARL_FUZZ_VERBOSE=1 prints each refused input's message (to read a regression run).
static bool verbose() {
  static const bool v = std::getenv("SPSARL_FUZZ_VERBOSE") != nullptr;
  return v;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string toml;
  std::vector<std::string> overrides;
  split_input(std::string_view(reinterpret_cast<const char*>(data), size), toml, overrides);
  try {
    const spsarl::config::Config c = spsarl::config::parse_config(toml, "fuzz.toml", overrides);
    // What train does with a loaded config: resolve, hash, and compare with itself.
    (void)c.hash();
    if (!spsarl::config::diff_resolved(c.resolved(), c.resolved()).empty()) __builtin_trap();
  } catch (const spsarl::config::ConfigError& e) {
    if (verbose()) std::fprintf(stderr, "%s\n", e.what());
  }
  return 0;
}
