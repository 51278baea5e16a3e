// `spsarl evaluate`: every check before the first episode, then the episodes and --out.
#include "spsarl/run/evaluate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <exception>
#include <functional>
#include <span>
#include <stdexcept>
#include <string_view>

#include "evaluate_internal.hpp"
#include "run_setup.hpp"
#include "spsarl/baselines/policy_theta.hpp"
#include "spsarl/dist/mpi_session.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/policy/esn.hpp"
#include "spsarl/run/config_from_log.hpp"
#include "spsarl/train/algorithm.hpp"
#include "spsarl/train/task_setup.hpp"

namespace spsarl::run {
namespace {

using detail::EvaluationPlan;

[[noreturn]] void bad(const std::string& why) { throw std::runtime_error(why); }

void check_sets(const std::vector<std::string>& sets, bool linear_policy) {
  const std::vector<config::KeyDoc> keys = config::key_reference();
  for (const std::string& s : sets) {
    const std::string key = s.substr(0, s.find('='));
    if (s.find('=') == std::string::npos)
      bad(fmt::format("--set {}: expected section.key=value", s));
    if (std::find(std::begin(kEvaluateSetKeys), std::end(kEvaluateSetKeys), key) !=
        std::end(kEvaluateSetKeys))
      continue;
    // A policy from a file has no training config: its environment's parameters are the user's.
    if (linear_policy && key.starts_with("env.params.")) continue;
    if (linear_policy)
      bad(fmt::format("--set {}: with --linear-policy only env.max_episode_steps and env.params.NAME may be set", s));
    std::vector<std::string> names;
    for (const auto& k : keys) names.push_back(k.key);
    const bool known = std::find(names.begin(), names.end(), key) != names.end();
    const auto best = config::closest_name(key, names);
    bad(known ? fmt::format(
                    "--set {}: evaluate may change only env.max_episode_steps; the policy, its "
                    "environment and everything training used come from the log",
                    s)
              : fmt::format("--set {}: unknown key{}", s,
                            best ? fmt::format(" (did you mean {}?)", *best) : ""));
  }
}

void check_options(const EvaluateOptions& o) {
  if (o.theta != "final" && o.theta != "initial" && o.theta != "best")
    bad(fmt::format("--theta {}: expected final, initial or best", o.theta));
  if (!core::find_enum<policy::ActionMode>(o.mode))
    bad(fmt::format("--mode {}: expected one of {}", o.mode, core::enum_list<policy::ActionMode>()));
  if (o.episodes <= 0 || o.episodes > kMaxEvaluationEpisodes)
    bad(fmt::format("--episodes {}: must be 1 .. {}", o.episodes, kMaxEvaluationEpisodes));
  if (o.trajectories && o.out.empty())
    bad("--trajectories needs --out EVAL.h5 (trajectories are not printed)");
  if (o.overwrite && o.out.empty()) bad("--overwrite needs --out");
  const bool linear = !o.linear_policy.empty();
  if (linear == !o.log.empty()) bad("give exactly one of --log RUN.h5 and --linear-policy FILE.h5");
  if (!linear && !o.env_id.empty()) bad("--env goes with --linear-policy (a run log names its environment)");
  if (linear && (o.theta != "final" || o.run))
    bad("--theta and --run choose a θ of a run log; a --linear-policy file holds one policy");
  check_sets(o.sets, linear);
  if (!o.out.empty()) detail::check_path_length(o.out, "--out");
}

// The run logs --log names: the file itself, or a directory's *.h5 files in name order.
std::vector<std::filesystem::path> list_logs(const EvaluateOptions& o) {
  std::error_code ec;
  if (!std::filesystem::exists(o.log, ec))
    bad(fmt::format("--log {}: no such file or directory", o.log.string()));
  if (!std::filesystem::is_directory(o.log, ec)) return {o.log};
  std::vector<std::filesystem::path> logs;
  for (const auto& e : std::filesystem::directory_iterator(o.log, ec))
    // An evaluation file written into the directory is not a run of the sweep.
    if (e.path().extension() == ".h5" && e.is_regular_file() && !io::is_evaluation_file(e.path()))
      logs.push_back(e.path());
  if (ec) bad(fmt::format("--log {}: cannot list the directory: {}", o.log.string(), ec.message()));
  std::sort(logs.begin(), logs.end());
  if (logs.empty())
    bad(fmt::format("--log {}: the directory holds no run log (*.h5)", o.log.string()));
  return logs;
}

}  // namespace

EvaluationPlan detail::plan_for(const std::filesystem::path& path, io::RunContents log, const EvaluateOptions& o) {
  std::vector<std::string> set_names;
  for (const std::string& s : o.sets) set_names.push_back("--set " + s);
  EvaluationPlan p{.path = path,
                   .config = config_from_log(path, {}, o.sets, set_names),
                   .policy = {},
                   .logged_reservoir = {},
                   .run = {},
                   .standardisation = {}};
  const std::unique_ptr<env::Env> env =
      env::make(p.config.env.id, p.config.env.options());
  p.step_values = static_cast<std::uint64_t>(2 * env->observation_dim()) + env->state().size() +
                  static_cast<std::uint64_t>(std::max(1, env->action_dim())) + 1;
  const policy::PolicyConfig policy = train::policy_config(p.config, *env);
  const optim::BlockLayout esn_layout = policy::policy_layout(policy);
  io::EvaluatedRun& r = p.run;
  try {
    p.policy = baselines::acting_policy(
        log.info.layout, detail::chosen_theta(log, o.theta, path, r), esn_layout);
  } catch (const std::invalid_argument& e) {
    bad(fmt::format("{}: cannot act with its θ: {}", path.string(), e.what()));
  }
  p.standardisation = detail::chosen_standardisation(
      log, p.config, o.theta, path, env::ObservationFilter(*env, p.config.env.observation).output_dim());
  p.logged_reservoir = log.info.theta_initial.head(std::min<Eigen::Index>(
      log.info.theta_initial.size(), policy::fixed_part_size(policy)));
  r.run = log.info.name, r.log = path.string(), r.method = log.info.method;
  r.head = std::string(policy::to_string(p.config.policy.head)), r.env_id = p.config.env.id;
  r.config_hash = log.info.config_hash, r.training_status = log.status;
  r.max_episode_steps = env->max_episode_steps();
  return p;
}

namespace {

// Every log read and checked; the plans in log order.
std::vector<EvaluationPlan> load_plans(const EvaluateOptions& o,
                                       const std::vector<std::filesystem::path>& logs) {
  std::vector<EvaluationPlan> plans;
  std::vector<std::string> names;
  for (const auto& path : logs) {
    io::RunContents log;
    try {
      log = io::read_run(path);
    } catch (const std::exception& e) {
      bad(fmt::format("cannot read the run log: {}", e.what()));
    }
    names.push_back(log.info.name);
    if (o.run && *o.run != log.info.name) continue;
    try {
      plans.push_back(detail::plan_for(path, std::move(log), o));
    } catch (const config::ConfigError& e) {
      bad(e.what());
    }
  }
  if (plans.empty())
    bad(fmt::format("--run {}: {} holds no such run (it has: {})", o.run.value_or(""),
                    o.log.string(), detail::join(names, ", ")));
  return plans;
}

void check_output(const EvaluateOptions& o, const std::vector<EvaluationPlan>& plans) {
  if (o.out.empty()) return;
  std::error_code ec;
  for (const EvaluationPlan& p : plans)
    if (std::filesystem::equivalent(p.path, o.out, ec))
      bad(fmt::format("--out {} is the run log being evaluated", o.out.string()));
  io::check_evaluation_output(o.out, o.overwrite);
  if (!o.trajectories) return;
  std::uint64_t bytes = 0;
  for (const EvaluationPlan& p : plans) {
    bytes += static_cast<std::uint64_t>(o.episodes) *
             static_cast<std::uint64_t>(p.run.max_episode_steps) * p.step_values * sizeof(double);
  }
  if (bytes > kMaxTrajectoryBytes)
    bad(fmt::format(
        "--trajectories: {} episodes of up to {} steps could hold {} MiB of trajectories, more "
        "than the "
        "{} MiB allowed; evaluate fewer episodes with --trajectories",
        o.episodes, plans.front().run.max_episode_steps, bytes >> 20, kMaxTrajectoryBytes >> 20));
}

// Runs `step` on every rank, then tells every rank whether any of them failed, so that no rank
// goes on into a collective that the others never reach (a hang), and all of them exit alike.
// A rank's own error is rethrown; the others name the step. (Ranks read their files themselves:
// a directory listed while a sweep writes into it, or a log busy for a moment, can differ.)
void on_every_rank(dist::Communicator* comm, std::string_view what, const std::function<void()>& step) {
  if (comm == nullptr) {
    step();
    return;
  }
  std::exception_ptr failure;
  try {
    step();
  } catch (...) {
    failure = std::current_exception();
  }
  std::uint64_t failed = failure ? 1 : 0;
  comm->allreduce_bor(std::span<std::uint64_t>(&failed, 1));
  if (failure) std::rethrow_exception(failure);
  if (failed != 0)
    throw std::runtime_error(fmt::format("another rank could not {} (do all ranks see the same files?)", what));
}

}  // namespace

EvaluationResult evaluate(const EvaluateOptions& o, dist::Communicator* comm) {
  check_options(o);
  std::vector<EvaluationPlan> plans;
  on_every_rank(comm, "read the logs and check --out", [&] {
    if (o.linear_policy.empty())
      plans = load_plans(o, list_logs(o));
    else
      plans.push_back(detail::linear_policy_plan(o));
    check_output(o, plans);
  });
  const auto mode = *core::find_enum<policy::ActionMode>(o.mode);  // checked by check_options
  EvaluationResult result;
  result.directory = !o.log.empty() && std::filesystem::is_directory(o.log) && !o.run;  // --run picks one run
  result.info = io::EvaluationInfo{.source = o.log.empty() ? o.linear_policy.string() : o.log.string(),
                                   .theta = o.log.empty() ? "linear-policy" : o.theta,
                                   .mode = o.mode,
                                   .seed = o.seed,
                                   .episodes = o.episodes,
                                   .sets = o.sets};
  if (result.directory) result.groups = detail::group_plans(o.log, plans);
  for (EvaluationPlan& p : plans) {
    detail::run_episodes(p, o, mode, comm);
    result.runs.push_back(std::move(p.run));
  }
  detail::summarise_groups(result.groups, result.runs);
  // Rank 0 writes --out; every rank learns whether it could.
  if (!o.out.empty())
    on_every_rank(comm, "write --out", [&] {
      if (comm == nullptr || comm->rank() == 0) io::write_evaluation_file(o.out, result.info, result.runs, o.overwrite);
    });
  return result;
}

}  // namespace spsarl::run
