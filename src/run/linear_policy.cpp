// Linear policies in ARS's convention (io::LinearPolicyFile): the plan that replays one through
// `spsarl evaluate --linear-policy`, and `spsarl export-policy`, which writes one from a run log.
//
// A file's policy is a = W (o − obs_mean) / obs_std + b on the full observation. spsarl's
// `linear` type computes a = W' s + b on the filter's output s = (o_kept − m) / sd, so a file
// becomes a config of that type on the full observation, with θ = [W | b] (the layout's one
// block, column-major) and the filter's standardisation replaced by the file's. Exporting goes
// the other way; a run on `positions` or `velocities` gets zero columns for the hidden components.
#include <fmt/format.h>

#include <stdexcept>

#include "evaluate_internal.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/policy/policy_type.hpp"
#include "spsarl/run/evaluate.hpp"
#include "spsarl/runlog/linear_policy_file.hpp"
#include "spsarl/train/task_setup.hpp"

namespace spsarl::run {
namespace detail {
namespace {

[[noreturn]] void refuse(const std::string& why) { throw std::runtime_error(why); }

// The config a file's policy runs under: `linear` on the full observation of `env_id`, in the
// file's env settings (an exported run's), then --set's.
config::Config linear_config(const EvaluateOptions& o, const io::LinearPolicyFile& f, const std::string& env_id,
                             bool continuous) {
  const std::string text = fmt::format(
      "[run]\nname = \"{}\"\n[env]\nid = \"{}\"\nobservation = \"full\"\n[policy]\ntype = \"linear\"\nhead = \"{}\"\n",
      o.linear_policy.stem().string(), env_id, continuous ? "deterministic" : "greedy");
  std::vector<std::string> sets, names;
  for (const std::string& s : f.env_settings) {
    sets.push_back(s);
    names.push_back(fmt::format("{} @env_settings {}", o.linear_policy.string(), s));
  }
  for (const std::string& s : o.sets) {
    sets.push_back(s);
    names.push_back("--set " + s);
  }
  try {
    return config::parse_config(text, "--linear-policy " + o.linear_policy.string(), sets, names);
  } catch (const config::ConfigError& e) {
    refuse(e.what());
  }
}

}  // namespace

EvaluationPlan linear_policy_plan(const EvaluateOptions& o) {
  const io::LinearPolicyFile f = io::read_linear_policy(o.linear_policy);
  const std::string file = o.linear_policy.string();
  if (!o.env_id.empty() && !f.env_id.empty() && o.env_id != f.env_id)
    refuse(fmt::format("--linear-policy {} was exported from a {} run; --env says {}", file, f.env_id, o.env_id));
  const std::string env_id = o.env_id.empty() ? f.env_id : o.env_id;
  if (env_id.empty()) refuse(fmt::format("--linear-policy {} does not name its environment: give --env ID", file));
  std::unique_ptr<env::Env> probe;
  try {
    probe = env::make(env_id, {});
  } catch (const std::invalid_argument& e) {
    refuse(fmt::format("--env {}: {}", env_id, e.what()));
  }
  const bool continuous = probe->action_type() == env::ActionType::kContinuous;
  EvaluationPlan p{.path = o.linear_policy,
                   .config = linear_config(o, f, env_id, continuous),
                   .policy = {},
                   .logged_reservoir = {},
                   .run = {},
                   .standardisation = {}};
  const std::unique_ptr<env::Env> e = env::make(p.config.env.id, p.config.env.options());
  const int n_obs = e->observation_dim();
  const int n_act = continuous ? e->action_dim() : e->num_actions();
  if (f.W.rows() != n_act || f.W.cols() != n_obs)
    refuse(fmt::format("--linear-policy {}: W is {} × {}, {} needs {} × {} ({} × observations)", file, f.W.rows(),
                       f.W.cols(), env_id, n_act, n_obs, continuous ? "actions" : "discrete actions"));
  // θ = [W | b], column-major: the linear type's one block (policy::policy_layout).
  Eigen::MatrixXd block(n_act, n_obs + 1);
  block.leftCols(n_obs) = f.W;
  block.col(n_obs) = f.b ? *f.b : Eigen::VectorXd::Zero(n_act);
  p.policy.esn_theta = Eigen::Map<const Eigen::VectorXd>(block.data(), block.size());
  const auto n = static_cast<std::size_t>(n_obs);
  EvaluationPlan::Standardisation z{std::vector<double>(n, 0.0), std::vector<double>(n, 1.0)};
  if (f.obs_mean) Eigen::Map<Eigen::VectorXd>(z.mean.data(), n_obs) = *f.obs_mean;
  if (f.obs_std) Eigen::Map<Eigen::VectorXd>(z.sd.data(), n_obs) = *f.obs_std;
  p.standardisation = std::move(z);
  p.clip_actions = f.clip_actions;
  p.step_values = static_cast<std::uint64_t>(2 * n_obs) + e->state().size() +
                  static_cast<std::uint64_t>(std::max(1, e->action_dim())) + 1;
  io::EvaluatedRun& r = p.run;
  r.run = o.linear_policy.stem().string(), r.log = file, r.method = "linear-policy";
  r.head = std::string(policy::to_string(p.config.policy.head)), r.env_id = env_id;
  r.training_status = f.source.empty() ? "external" : "exported from " + f.source;
  r.theta_iteration = -1;
  r.max_episode_steps = e->max_episode_steps();
  return p;
}

}  // namespace detail

void export_linear_policy(const ExportPolicyOptions& o) {
  EvaluateOptions eo;
  eo.log = o.log;
  eo.theta = o.theta;
  eo.run = o.run;
  if (o.theta != "final" && o.theta != "initial" && o.theta != "best")
    throw std::runtime_error(fmt::format("--theta {}: expected final, initial or best", o.theta));
  io::RunContents log;
  try {
    log = io::read_run(o.log);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("cannot read the run log: {}", e.what()));
  }
  if (o.run && *o.run != log.info.name)
    throw std::runtime_error(fmt::format("--run {}: {} holds run '{}'", *o.run, o.log.string(), log.info.name));
  const std::string name = log.info.name;
  detail::EvaluationPlan plan = detail::plan_for(o.log, std::move(log), eo);
  const config::Config& c = plan.config;
  const std::string where = fmt::format("{}: run '{}'", o.log.string(), name);
  if (c.run.method != config::Method::kSpsa || c.policy.type != policy::PolicyType::kLinear)
    throw std::runtime_error(fmt::format("{} is not an SPSA run of policy.type 'linear' (method '{}', type '{}'): "
                                         "only a linear policy is a linear-policy file",
                                         where, config::to_string(c.run.method), policy::to_string(c.policy.type)));
  if (c.policy.head != policy::HeadKind::kDeterministic && c.policy.head != policy::HeadKind::kGreedy)
    throw std::runtime_error(fmt::format("{} acts with the '{}' head; a linear-policy file holds the deterministic "
                                         "(continuous) or greedy (discrete) head's policy",
                                         where, policy::to_string(c.policy.head)));
  const train::TaskSetup task = train::make_task_setup(c);
  const env::ObservationFilter& filter = *task.filter;
  const int n_obs = task.env->observation_dim(), n_in = filter.output_dim();
  const auto n_out = static_cast<Eigen::Index>(task.policy.n_outputs);
  const Eigen::Map<const Eigen::MatrixXd> block(plan.policy.esn_theta.data(), n_out, n_in + 1);
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(n_out, n_obs);
  Eigen::VectorXd obs_mean = Eigen::VectorXd::Zero(n_obs), obs_std = Eigen::VectorXd::Ones(n_obs);
  const std::span<const double> mean = plan.standardisation ? plan.standardisation->mean : filter.mean();
  const std::span<const double> sd = plan.standardisation ? plan.standardisation->sd : filter.sd();
  for (int j = 0; j < n_in; ++j) {
    const int k = filter.kept_indices()[static_cast<std::size_t>(j)];
    w.col(k) = block.col(j);
    obs_mean[k] = mean[static_cast<std::size_t>(j)];
    obs_std[k] = sd[static_cast<std::size_t>(j)];
  }
  io::LinearPolicyFile f;
  f.W = std::move(w);
  f.b = Eigen::VectorXd(block.col(n_in));
  f.obs_mean = std::move(obs_mean);
  f.obs_std = std::move(obs_std);
  f.clip_actions = c.policy.head == policy::HeadKind::kDeterministic;
  f.env_id = c.env.id;
  f.source = fmt::format("{} (run '{}', theta {})", o.log.string(), name, o.theta);
  // The env the policy was trained in, for a replay to start from (its --set still wins).
  for (const auto& [key, value] : c.resolved()) {
    if (key == "env.max_episode_steps" && value != "default") f.env_settings.push_back(key + "=" + value);
    if (!key.starts_with("env.params.")) continue;
    // A parameter is a float: its shortest text may read as an integer ("-0", "1e16" as digits).
    const bool integral = value.find_first_of(".eEn") == std::string::npos;
    f.env_settings.push_back(key + "=" + value + (integral ? ".0" : ""));
  }
  io::write_linear_policy(o.out, f);
}

}  // namespace spsarl::run
