// What this binary is: version, the git commit it was built from, build type and compiler,
// embedded at build time (cmake/SpsarlBuildInfoScript.cmake). `spsarl --version` prints it and
// every run log records it.
#pragma once

#include <string>

namespace spsarl {

struct BuildInfo {
  const char* version;       ///< project version, e.g. "0.1.0"
  const char* git_commit;    ///< `git rev-parse HEAD`, or "unknown" outside a git checkout
  const char* git_describe;  ///< `git describe --always --dirty --abbrev=12`, or "unknown"
  const char* build_type;    ///< CMake build type, e.g. "Release"
  const char* compiler;      ///< CMake compiler id and version, e.g. "GNU 12.2.0"
};

/// The build's identity (compiled from a file generated at every build).
const BuildInfo& build_info() noexcept;

/// The text of `spsarl --version`: one line per field.
std::string version_text();

}  // namespace spsarl
