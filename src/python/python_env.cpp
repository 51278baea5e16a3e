// The Gymnasium-API Python object behind a registered id (python_env.hpp).
#include "python_env.hpp"

#include <fmt/format.h>
#include <pybind11/numpy.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <stdexcept>

#include "spsarl/env/classic_control.hpp"
#include "spsarl/env/registry.hpp"

namespace py = pybind11;

namespace spsarl::python {
namespace {

bool same_spec(const env::EnvSpec& a, const env::EnvSpec& b) {
  return a.id == b.id && a.observation_low == b.observation_low && a.observation_high == b.observation_high &&
         a.position_indices == b.position_indices && a.num_actions == b.num_actions && a.action_low == b.action_low &&
         a.action_high == b.action_high && a.state_dim == b.state_dim && a.max_episode_steps == b.max_episode_steps;
}

// The ids this process registered. Never freed: the registry's factories (static, destroyed after
// the interpreter) share the sources, and a Python object must not be released without it.
std::map<std::string, std::shared_ptr<PythonEnvSource>>& sources() {
  static auto* all = new std::map<std::string, std::shared_ptr<PythonEnvSource>>();
  return *all;
}

}  // namespace

void register_python_env(env::EnvSpec spec, py::object env) {
  auto& all = sources();
  if (const auto it = all.find(spec.id); it != all.end()) {
    if (!same_spec(it->second->spec, spec))
      throw std::invalid_argument(
          fmt::format("environment id '{}' was registered in this process with other spaces or time limit; use another "
                      "env_id for a different environment",
                      spec.id));
    it->second->env = std::move(env);
    return;
  }
  auto source = std::make_shared<PythonEnvSource>(PythonEnvSource{spec, std::move(env)});
  env::register_env(spec, [source](const env::EnvSpec&, const env::Options& options) -> std::unique_ptr<env::Env> {
    return std::make_unique<PythonEnv>(source, options);
  });
  all.emplace(spec.id, std::move(source));
}

PythonEnv::PythonEnv(std::shared_ptr<PythonEnvSource> source, const env::Options& options)
    : source_(std::move(source)),
      max_steps_(env::detail::checked_max_episode_steps(source_->spec.id, options, source_->spec.max_episode_steps)),
      obs_(static_cast<std::size_t>(source_->spec.observation_dim()), 0.0),
      action_(static_cast<std::size_t>(source_->spec.action_dim()), 0.0) {}

void PythonEnv::read_observation(const py::handle& obs, const char* where) {
  // Gymnasium's observations are float32 arrays: read them in place (exact: float to double),
  // without the temporary float64 array a conversion would make every step.
  if (py::isinstance<py::array_t<float, py::array::c_style>>(obs)) {
    const auto a = py::reinterpret_borrow<py::array_t<float, py::array::c_style>>(obs);
    check_observation_size(static_cast<std::size_t>(a.size()), where);
    std::copy_n(a.data(), obs_.size(), obs_.begin());
    return;
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(obs);
  if (!a)
    throw std::invalid_argument(
        fmt::format("{}: {} returned an observation that is not an array of numbers", spec().id, where));
  check_observation_size(static_cast<std::size_t>(a.size()), where);
  std::copy_n(a.data(), obs_.size(), obs_.begin());
}

void PythonEnv::check_observation_size(std::size_t size, const char* where) const {
  if (size != obs_.size())
    throw std::invalid_argument(fmt::format("{}: {} returned an observation of {} values; observation_space has {}",
                                            spec().id, where, size, obs_.size()));
}

std::span<const double> PythonEnv::reset(std::uint64_t seed) {
  const py::object result = source_->env.attr("reset")(py::arg("seed") = seed);
  if (!py::isinstance<py::tuple>(result) || py::len(result) != 2)
    throw std::invalid_argument(fmt::format("{}: reset(seed=...) must return (observation, info)", spec().id));
  read_observation(py::reinterpret_borrow<py::tuple>(result)[0], "reset");
  elapsed_ = 0;
  phase_ = Phase::kRunning;
  return obs_;
}

void PythonEnv::check_steppable() const {
  if (phase_ == Phase::kRunning) [[likely]]
    return;
  if (phase_ == Phase::kNeedsReset) env::detail::throw_step_before_reset(spec().id);
  env::detail::throw_step_after_done(spec().id);
}

env::StepResult PythonEnv::finish(const py::handle& result) {
  if (!py::isinstance<py::tuple>(result) || py::len(result) != 5)
    throw std::invalid_argument(
        fmt::format("{}: step(action) must return (observation, reward, terminated, truncated, info)", spec().id));
  const auto t = py::reinterpret_borrow<py::tuple>(result);
  read_observation(t[0], "step");
  ++elapsed_;
  // The TimeLimit of the config (or the spec's default) on top of the environment's own.
  const env::StepResult r{t[1].cast<double>(), t[2].cast<bool>(), t[3].cast<bool>() || elapsed_ >= max_steps_};
  if (r.done()) phase_ = Phase::kDone;
  return r;
}

env::StepResult PythonEnv::step(int action) {
  if (spec().num_actions == 0) [[unlikely]]
    env::detail::throw_wrong_action_kind(spec().id, false);
  if (action < 0 || action >= spec().num_actions) [[unlikely]]
    env::detail::throw_discrete_action_out_of_range(spec().id, action, spec().num_actions);
  check_steppable();
  return finish(source_->env.attr("step")(action));
}

env::StepResult PythonEnv::step(std::span<const double> action) {
  if (spec().num_actions > 0) [[unlikely]]
    env::detail::throw_wrong_action_kind(spec().id, true);
  if (action.size() != action_.size()) [[unlikely]]
    env::detail::throw_wrong_action_size(spec().id, action.size(), spec().action_dim());
  for (std::size_t i = 0; i < action.size(); ++i) {
    if (std::isnan(action[i])) [[unlikely]]
      env::detail::throw_nan_action(spec().id);
    action_[i] = std::clamp(action[i], spec().action_low[i], spec().action_high[i]);
  }
  check_steppable();
  // A fresh array each step: the environment may keep the action it was given.
  py::array_t<double> a(static_cast<py::ssize_t>(action_.size()));
  std::copy(action_.begin(), action_.end(), a.mutable_data());
  return finish(source_->env.attr("step")(a));
}

void PythonEnv::set_state(std::span<const double> /*state*/, std::optional<int> /*elapsed_steps*/) {
  throw std::logic_error(fmt::format("{}: a Python environment's state cannot be set from spsarl", spec().id));
}

}  // namespace spsarl::python
