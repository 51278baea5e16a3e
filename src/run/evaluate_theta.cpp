// Which θ of a run log `spsarl evaluate --theta` acts with: theta_initial, theta_final, or
// theta_best once it is shown to be the θ of the log's best eval_return (METHOD.md); and, with
// observation normalisation, the standardisation that θ was evaluated with in training.
#include <fmt/format.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "evaluate_internal.hpp"
#include "spsarl/env/observation_stats.hpp"
#include "spsarl/train/algorithm.hpp"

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

std::optional<EvaluationPlan::Standardisation> chosen_standardisation(const io::RunContents& log,
                                                                      const config::Config& c, const std::string& theta,
                                                                      const std::filesystem::path& path, int kept) {
  // theta_initial ran iteration 0 with the filter's own standardisation, as any run without
  // normalisation does throughout.
  if (!c.spsa.normalize_observations || theta == "initial") return std::nullopt;
  const std::string run = fmt::format("{}: run '{}'", path.string(), log.info.name);
  // The filter is part of the policy: θ without its statistics would see other inputs.
  std::span<const double> record;
  if (theta == "best") {
    if (!log.theta_best || !log.theta_best->found())
      throw std::logic_error("chosen_standardisation before chosen_theta accepted θ_best");
    const Eigen::VectorXd& v = log.theta_best->observation_stats;
    if (v.size() == 0)
      bad(
          fmt::format("{} normalised its observations, and the statistics in force at θ_best's iteration are not "
                      "recorded (θ_best was found by an spsarl that did not keep them); evaluate --theta final or "
                      "--theta initial",
                      run));
    record = {v.data(), static_cast<std::size_t>(v.size())};
  } else {
    const auto it = log.vectors.find(train::SpsaAlgorithm::kObservationStats);
    if (it == log.vectors.end())
      bad(fmt::format("{} normalised its observations but the log has no {} beside theta_final (a damaged log?)", run,
                      train::SpsaAlgorithm::kObservationStats));
    record = it->second;
  }
  env::ObservationStats st;
  try {
    st = env::ObservationStats::from_vector(record);
  } catch (const std::invalid_argument& e) {
    bad(fmt::format("{}: {}", run, e.what()));
  }
  if (st.dim() != kept)
    bad(
        fmt::format("{}: the observation statistics of theta_{} have {} components, its observation filter keeps {} "
                    "(a damaged log?)",
                    run, theta, st.dim(), kept));
  if (st.count() < 2) return std::nullopt;  // fewer: training never replaced the filter's own
  EvaluationPlan::Standardisation z{std::vector<double>(static_cast<std::size_t>(st.dim())),
                                    std::vector<double>(static_cast<std::size_t>(st.dim()))};
  st.standardisation(c.spsa.observation_sd_floor, z.mean, z.sd);
  return z;
}

}  // namespace spsarl::run::detail
