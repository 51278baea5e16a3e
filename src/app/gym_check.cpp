// `spsarl gym-check DIR` (see gym_check.hpp).
#include "app/gym_check.hpp"

#include <fmt/format.h>

#include <ostream>

#include "spsarl/check/reference_check.hpp"

namespace spsarl::app {

int run_gym_check(const std::filesystem::path& dir, std::ostream& out, std::ostream& err) {
  const check::DirectoryReport report = check::check_directory(dir);
  for (const std::string& w : report.warnings) err << "gym-check: warning: " << w << '\n';
  for (const std::string& e : report.errors) err << "gym-check: error: " << e << '\n';
  for (const check::FileReport& f : report.files) {
    for (const std::string& m : f.messages) err << "gym-check: mismatch: " << m << '\n';
    if (f.mismatch_count > static_cast<long>(f.messages.size())) {
      err << fmt::format("gym-check: {}: {} more mismatches\n", f.file,
                         f.mismatch_count - static_cast<long>(f.messages.size()));
    }
    out << fmt::format(
        "{} ({}, env by {}): {} episodes, {} steps, one-step max diff {:.3g}, whole-episode max "
        "diff {:.3g} ({} of {} episodes checked), bit-exact {}{}\n",
        f.env_id, f.file, f.env_source, f.episodes, f.steps, f.max_one_step_diff, f.max_whole_episode_diff,
        f.whole_episodes_checked, f.episodes, f.bit_exact ? "yes" : "no", f.passed() ? "" : " MISMATCH");
  }
  const bool ok = report.ok();
  out << (ok ? "gym-check: all environments match\n" : "gym-check: FAILED\n");
  return ok ? 0 : 1;
}

}  // namespace spsarl::app
