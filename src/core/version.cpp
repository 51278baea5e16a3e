// The library's version string, compiled in once so every layer reports the same one.
#include "spsarl/version.hpp"

namespace spsarl {
const char* version() noexcept { return kVersion; }
}  // namespace spsarl
