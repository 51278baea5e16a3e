// `spsarl gym-check DIR`: replays Gymnasium reference trajectories through the C++
// environments and reports whether they match (the checker itself is
// spsarl/check/reference_check.hpp).
#pragma once

#include <filesystem>
#include <iosfwd>

namespace spsarl::app {

/// Checks every trajectory CSV in `dir` (format of tests/data/README.md). Prints one line per
/// environment to `out` (episodes, largest one-step and whole-episode differences, bit-exact
/// yes/no) and every problem to `err` as "file:line[, column N (name)]: ...". Returns 0 when
/// every file parsed and matched within the tolerances, 1 otherwise.
int run_gym_check(const std::filesystem::path& dir, std::ostream& out, std::ostream& err);

}  // namespace spsarl::app
