// Which θ of a run log `spsarl evaluate --theta` acts with: theta_initial, theta_final, or
// theta_best once it is shown to be the θ of the log's best eval_return (METHOD.md).
#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "evaluate_internal.hpp"

namespace spsarl::run::detail {
namespace {

[[noreturn]] void bad(const std::string& why) { throw std::runtime_error(why); }

// The log's theta_best if it is the θ of its best row; otherwise the reason, naming the way out.
const io::BestTheta& usable_best(const io::RunContents& log, const std::string& run,
                                 const std::string& path) {
  if (!log.theta_best)
    bad(fmt::format(
        "{} has no theta_best: its log was written by an spsarl that did not record θ_best; "
        "evaluate --theta final or --theta initial",
        run));
  const io::BestTheta& b = *log.theta_best;
  if (!b.found())
    bad(fmt::format(
        "{} has no θ_best yet: none of its iterations {} .. {} had a non-NaN eval_return when "
        "theta_best was last written (at a checkpoint or the end of a session), or the run was "
        "killed while writing it; evaluate --theta final or --theta initial, or resume it with "
        "spsarl train --resume --out {}",
        run, b.first_iteration, b.next_iteration - 1, path));
  const auto k = static_cast<std::size_t>(b.iteration);
  if (b.theta.size() != log.info.theta_initial.size() || k >= log.rows.size() ||
      log.rows[k].iteration != b.iteration ||
      std::bit_cast<std::uint64_t>(log.rows[k].eval_return) !=
          std::bit_cast<std::uint64_t>(b.eval_return))
    bad(fmt::format(
        "{}: theta_best (iteration {}, eval_return {}, {} values) does not match the log's "
        "iterations/eval_return and θ size (a damaged log?)",
        run, b.iteration, b.eval_return, b.theta.size()));
  // A run resumed from a checkpoint that did not track θ_best: its earlier θ are unknown, so
  // θ_best stands for the run only if no earlier row did as well (a tie keeps the earlier).
  for (std::size_t i = 0; i < log.rows.size() && log.rows[i].iteration < b.first_iteration; ++i)
    if (log.rows[i].eval_return >= b.eval_return)
      bad(fmt::format(
          "{}: θ_best was tracked from iteration {} on only (the run resumed there from a "
          "checkpoint of an spsarl that did not track it), and iteration {} before that had an "
          "eval_return of {} >= θ_best's {}; its θ was not kept: evaluate --theta final or "
          "--theta initial",
          run, b.first_iteration, log.rows[i].iteration, log.rows[i].eval_return, b.eval_return));
  return b;
}

}  // namespace

const Eigen::VectorXd& chosen_theta(const io::RunContents& log, const std::string& theta,
                                    const std::filesystem::path& path, io::EvaluatedRun& r) {
  const std::string run = fmt::format("{}: run '{}'", path.string(), log.info.name);
  if (theta == "initial") {
    r.theta_iteration = 0;
    return log.info.theta_initial;
  }
  if (theta == "best") {
    const io::BestTheta& b = usable_best(log, run, path.string());
    r.theta_iteration = b.iteration + 1;
    r.best = io::BestChoice{.iteration = b.iteration,
                            .eval_return = b.eval_return,
                            .first_iteration = b.first_iteration,
                            .next_iteration = b.next_iteration};
    return b.theta;
  }
  if (!log.theta_final)
    bad(fmt::format(
        "{} has no theta_final (status '{}': the run did not finish, e.g. it was killed); "
        "evaluate --theta initial or --theta best, or finish it with spsarl train --resume --out "
        "{}",
        run, log.status, path.string()));
  r.theta_iteration = static_cast<std::int64_t>(log.rows.size());
  return *log.theta_final;
}

}  // namespace spsarl::run::detail
