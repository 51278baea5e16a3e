// A Python object with Gymnasium's API as an spsarl environment (env::Env), so that `spsarl.train`
// trains on it exactly as on a built-in one: registered under an id (env::register_env), made by
// the trainer on every rank, reset with the episode's keyed seed and stepped from C++.
//
// The Python object is called with the GIL held (the trainer runs in the calling thread, which
// holds it), and never from two episodes at once: spsarl runs one episode at a time per process,
// so every instance `make` returns for the id shares the one Python object.
#pragma once

#include <pybind11/pybind11.h>

#include <memory>
#include <string>
#include <vector>

#include "spsarl/env/env.hpp"
#include "spsarl/env/spec.hpp"

namespace spsarl::python {

/// The Python environment behind an id, and the spec it was registered with.
struct PythonEnvSource {
  env::EnvSpec spec;
  pybind11::object env;  ///< has reset(seed=...) and step(action), Gymnasium's signatures
};

/// Registers `source` under source.spec.id, or, if this process registered that id before, puts
/// `source.env` behind it (the spec must then be the same: the registry keeps the first).
/// Throws std::invalid_argument for a built-in id, a bad spec or a different spec.
void register_python_env(env::EnvSpec spec, pybind11::object env);

class PythonEnv final : public env::Env {
 public:
  PythonEnv(std::shared_ptr<PythonEnvSource> source, const env::Options& options);

  [[nodiscard]] std::string_view id() const noexcept override { return spec().id; }
  [[nodiscard]] int observation_dim() const noexcept override { return spec().observation_dim(); }
  [[nodiscard]] std::span<const double> observation_low() const noexcept override { return spec().observation_low; }
  [[nodiscard]] std::span<const double> observation_high() const noexcept override { return spec().observation_high; }
  [[nodiscard]] std::span<const int> position_indices() const noexcept override { return spec().position_indices; }
  [[nodiscard]] env::ActionType action_type() const noexcept override { return spec().action_type(); }
  [[nodiscard]] int num_actions() const noexcept override { return spec().num_actions; }
  [[nodiscard]] int action_dim() const noexcept override { return spec().action_dim(); }
  [[nodiscard]] std::span<const double> action_low() const noexcept override { return spec().action_low; }
  [[nodiscard]] std::span<const double> action_high() const noexcept override { return spec().action_high; }
  [[nodiscard]] int max_episode_steps() const noexcept override { return max_steps_; }
  [[nodiscard]] int elapsed_steps() const noexcept override { return elapsed_; }

  /// env.reset(seed=seed); the observation must have observation_dim() numbers.
  std::span<const double> reset(std::uint64_t seed) override;
  /// env.step(action) with a Python int; the time limit is applied on top of the env's own.
  env::StepResult step(int action) override;
  /// env.step(action) with a float64 numpy array, clipped to the bounds first.
  env::StepResult step(std::span<const double> action) override;
  [[nodiscard]] std::span<const double> observation() const noexcept override { return obs_; }
  /// The last observation: a Python environment's internal state is its own.
  [[nodiscard]] std::span<const double> state() const noexcept override { return obs_; }
  /// Throws std::logic_error: a Python environment's state cannot be set from spsarl.
  void set_state(std::span<const double> state, std::optional<int> elapsed_steps = {}) override;
  [[nodiscard]] std::unique_ptr<Env> clone() const override { return std::make_unique<PythonEnv>(*this); }

 private:
  [[nodiscard]] const env::EnvSpec& spec() const noexcept { return source_->spec; }
  env::StepResult finish(const pybind11::handle& result);
  void read_observation(const pybind11::handle& obs, const char* where);
  void check_observation_size(std::size_t size, const char* where) const;
  void check_steppable() const;

  std::shared_ptr<PythonEnvSource> source_;
  int max_steps_;
  int elapsed_ = 0;
  enum class Phase : unsigned char { kNeedsReset, kRunning, kDone } phase_ = Phase::kNeedsReset;
  std::vector<double> obs_;
  std::vector<double> action_;
};

}  // namespace spsarl::python
