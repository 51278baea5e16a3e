// spsarl._core.Policy: a trained policy from its run log, stepped one action at a time from Python,
// acting exactly as `spsarl evaluate` does (policy::run_episode's step loop: filter, ESN step, the
// baseline's readout if any, the head), on the same θ checks and with the same observation
// standardisation (run/evaluate_internal.hpp).
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

#include "bindings.hpp"
#include "run/evaluate_internal.hpp"
#include "spsarl/baselines/policy_theta.hpp"
#include "spsarl/policy/head.hpp"
#include "spsarl/policy/rollout.hpp"
#include "spsarl/rng/keyed.hpp"
#include "spsarl/run/config_from_log.hpp"
#include "spsarl/runlog/run_log.hpp"
#include "spsarl/train/policy_evaluator.hpp"
#include "spsarl/train/task_setup.hpp"

namespace py = pybind11;

namespace spsarl::python {
namespace {

class Policy {
 public:
  Policy(const std::string& path, const std::string& theta, const std::string& mode)
      : config_(load_config(path)),
        setup_(train::make_task_setup(config_)),
        policy_(setup_.policy, setup_.head),
        mode_(parse_mode(mode)) {
    if (theta != "final" && theta != "initial" && theta != "best")
      throw std::invalid_argument(fmt::format("theta={}: expected \"final\", \"initial\" or \"best\"", theta));
    io::RunContents log = io::read_run(path);
    const optim::BlockLayout esn_layout = setup_.layout;
    io::EvaluatedRun r;
    baselines::ActingPolicy acting = [&] {
      try {
        return baselines::acting_policy(log.info.layout, run::detail::chosen_theta(log, theta, path, r), esn_layout);
      } catch (const std::invalid_argument& e) {
        throw std::runtime_error(fmt::format("{}: cannot act with its θ: {}", path, e.what()));
      }
    }();
    // As `spsarl evaluate`: the reservoir is rebuilt from the config, and must be the log's.
    const Eigen::VectorXd& logged = log.info.theta_initial;
    const Eigen::Index n = std::min<Eigen::Index>(logged.size(), policy::fixed_part_size(setup_.policy));
    if (n > setup_.theta_initial.size() || logged.head(n) != setup_.theta_initial.head(n))
      throw std::runtime_error(path +
                               ": the reservoir rebuilt from its config differs from its theta_initial (a log of an "
                               "spsarl version that initialised differently?)");
    if (acting.esn_theta.size() != setup_.theta_initial.size())
      throw std::runtime_error(fmt::format("{}: the policy θ has {} parameters, the config's ESN needs {}", path,
                                           acting.esn_theta.size(), setup_.theta_initial.size()));
    // As `spsarl evaluate`: a normalised run's θ acts on the inputs standardised as in training.
    if (const auto z = run::detail::chosen_standardisation(log, config_, theta, path, setup_.filter->output_dim()))
      setup_.filter->set_standardisation(z->mean, z->sd);
    theta_ = std::move(acting.esn_theta);
    readout_ = std::move(acting.readout);
    theta_iteration_ = r.theta_iteration;
    run_name_ = log.info.name;
    policy_.check_compatible(*setup_.env, *setup_.filter);
    policy_.set_theta({theta_.data(), static_cast<std::size_t>(theta_.size())});
  }

  // Episode `episode` of evaluation seed `seed`: a zero reservoir and that episode's action stream.
  void reset(std::uint64_t seed, std::int64_t episode) {
    if (episode < 0) throw std::invalid_argument(fmt::format("episode={}: must be >= 0", episode));
    policy_.reset();
    actions_ = rng::Stream(train::evaluation_key(seed, episode, rng::Purpose::kEvalAction));
    started_ = true;
  }

  py::object act(const py::array_t<double, py::array::c_style | py::array::forcecast>& obs) {
    if (!started_) throw std::logic_error("Policy.act before Policy.reset: call reset(seed) at each episode start");
    const env::Env& e = *setup_.env;
    if (obs.ndim() != 1 || obs.size() != e.observation_dim())
      throw std::invalid_argument(
          fmt::format("act: the observation has {} values; {} has {}", obs.size(), e.id(), e.observation_dim()));
    const std::span<double> s = policy_.input_buffer();
    setup_.filter->apply({obs.data(), static_cast<std::size_t>(obs.size())}, s);
    std::span<const double> y = policy_.core().step(std::span<const double>(s));
    if (readout_) y = readout_->apply(policy_.core().features());
    for (const double v : y)
      if (!std::isfinite(v))
        throw PolicyDiverged("the ESN output is not finite: the policy diverged (evaluate scores the episode NaN)");
    const std::span<double> a = policy_.action_buffer();
    using policy::HeadKind;
    const bool mean = mode_ == policy::ActionMode::kMean;
    switch (policy_.head()) {
      case HeadKind::kGreedy:
        return py::int_(policy::greedy_action(y));
      case HeadKind::kSoftmax:
        return py::int_(mean ? policy::greedy_action(y) : policy::softmax_action(y, actions_));
      case HeadKind::kGaussian:
        if (mean)
          policy::gaussian_mean_action(y, e.action_low(), e.action_high(), a);
        else
          policy::gaussian_action(y, e.action_low(), e.action_high(), actions_, a);
        break;
      case HeadKind::kDeterministic:
        policy::deterministic_action(y, e.action_low(), e.action_high(), a);
        break;
    }
    return py::array_t<double>(static_cast<py::ssize_t>(a.size()), a.data());
  }

  [[nodiscard]] std::string head() const { return std::string(policy::to_string(policy_.head())); }
  [[nodiscard]] std::string env_id() const { return config_.env.id; }
  [[nodiscard]] std::optional<int> max_episode_steps() const { return config_.env.max_episode_steps; }
  [[nodiscard]] std::int64_t theta_iteration() const { return theta_iteration_; }
  [[nodiscard]] const std::string& run_name() const { return run_name_; }
  [[nodiscard]] py::array_t<double> theta() const {
    return py::array_t<double>(static_cast<py::ssize_t>(theta_.size()), theta_.data());
  }

 private:
  static config::Config load_config(const std::string& path) {
    try {
      return run::config_from_log(path);
    } catch (const config::ConfigError& e) {
      throw std::runtime_error(e.what());
    }
  }
  static policy::ActionMode parse_mode(const std::string& mode) {
    if (const auto m = core::find_enum<policy::ActionMode>(mode)) return *m;
    throw std::invalid_argument(fmt::format("mode={}: expected one of {}", mode, core::enum_list<policy::ActionMode>()));
  }

  config::Config config_;
  train::TaskSetup setup_;
  policy::Policy policy_;
  policy::ActionMode mode_;
  Eigen::VectorXd theta_;
  std::optional<policy::LinearReadout> readout_;
  rng::Stream actions_{0, rng::Purpose::kEvalAction};
  bool started_ = false;
  std::int64_t theta_iteration_ = -1;
  std::string run_name_;
};

}  // namespace

void bind_policy(py::module_& m) {
  py::class_<Policy>(m, "Policy")
      .def(py::init<const std::string&, const std::string&, const std::string&>(), py::arg("path"),
           py::arg("theta") = "final", py::arg("mode") = "sample")
      .def("reset", &Policy::reset, py::arg("seed"), py::arg("episode") = 0)
      .def("act", &Policy::act, py::arg("obs"))
      .def_property_readonly("head", &Policy::head)
      .def_property_readonly("env_id", &Policy::env_id)
      .def_property_readonly("max_episode_steps", &Policy::max_episode_steps)
      .def_property_readonly("theta_iteration", &Policy::theta_iteration)
      .def_property_readonly("run_name", &Policy::run_name)
      .def_property_readonly("theta", &Policy::theta);
}

}  // namespace spsarl::python
