// spsarl._core.Env: a built-in (or registered) environment made by env::make, with Gymnasium's
// reset/step signatures, for driving episodes from Python; and the evaluation episode seeds.
#include <fmt/format.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <optional>
#include <string>

#include "bindings.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/rng/keyed.hpp"
#include "spsarl/train/policy_evaluator.hpp"

namespace py = pybind11;

namespace spsarl::python {
namespace {

py::array_t<double> to_array(std::span<const double> v) {
  return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

class Env {
 public:
  Env(const std::string& id, std::optional<int> max_episode_steps)
      : env_(env::make(id, env::Options{.max_episode_steps = max_episode_steps})) {}

  py::tuple reset(std::uint64_t seed) { return py::make_tuple(to_array(env_->reset(seed)), py::dict()); }

  py::tuple step(const py::object& action) {
    env::StepResult r;
    if (env_->action_type() == env::ActionType::kDiscrete) {
      r = env_->step(action.cast<int>());
    } else {
      const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(action);
      if (!a) throw std::invalid_argument(fmt::format("{}: a continuous action is an array of numbers", env_->id()));
      r = env_->step(std::span<const double>(a.data(), static_cast<std::size_t>(a.size())));
    }
    return py::make_tuple(to_array(env_->observation()), r.reward, r.terminated, r.truncated, py::dict());
  }

  [[nodiscard]] const env::Env& get() const { return *env_; }

 private:
  std::unique_ptr<env::Env> env_;
};

}  // namespace

void bind_env(py::module_& m) {
  py::class_<Env>(m, "Env")
      .def(py::init<const std::string&, std::optional<int>>(), py::arg("id"), py::arg("max_episode_steps") = py::none())
      .def("reset", &Env::reset, py::arg("seed"))
      .def("step", &Env::step, py::arg("action"))
      .def_property_readonly("id", [](const Env& e) { return std::string(e.get().id()); })
      .def_property_readonly("observation_low", [](const Env& e) { return to_array(e.get().observation_low()); })
      .def_property_readonly("observation_high", [](const Env& e) { return to_array(e.get().observation_high()); })
      .def_property_readonly("position_indices",
                             [](const Env& e) {
                               const auto p = e.get().position_indices();
                               return std::vector<int>(p.begin(), p.end());
                             })
      .def_property_readonly("num_actions", [](const Env& e) { return e.get().num_actions(); })
      .def_property_readonly("action_low", [](const Env& e) { return to_array(e.get().action_low()); })
      .def_property_readonly("action_high", [](const Env& e) { return to_array(e.get().action_high()); })
      .def_property_readonly("max_episode_steps", [](const Env& e) { return e.get().max_episode_steps(); })
      .def_property_readonly("elapsed_steps", [](const Env& e) { return e.get().elapsed_steps(); })
      .def_property_readonly("state", [](const Env& e) { return to_array(e.get().state()); });
  m.def("builtin_ids", [] {
    std::vector<std::string> ids;
    for (const auto id : env::builtin_ids()) ids.emplace_back(id);
    return ids;
  });
  m.def("registered_ids", &env::registered_ids);
  m.def(
      "evaluation_env_seed",
      [](std::uint64_t seed, std::int64_t episode) {
        if (episode < 0) throw std::invalid_argument(fmt::format("episode={}: must be >= 0", episode));
        return rng::derive_seed(train::evaluation_key(seed, episode, rng::Purpose::kEvalEnvReset));
      },
      py::arg("seed"), py::arg("episode"));
}

}  // namespace spsarl::python
