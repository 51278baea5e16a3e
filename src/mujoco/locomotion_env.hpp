// One locomotion task on a shared mjModel and its own mjData: Gymnasium's v4 MujocoEnv step
// (ctrl = action, frame_skip × mj_step, then mj_rnePostConstraint) with the task's observation,
// reward terms, healthy ranges and reset noise (locomotion.cpp describes each task).
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>

#include "model.hpp"
#include "spsarl/env/custom_env.hpp"

namespace spsarl::mujoco::detail {

/// Which healthy check a task has (Gymnasium's is_healthy).
enum class Health {
  kAlways,    ///< no check (Swimmer, HalfCheetah)
  kHopper,    ///< z = qpos[1], the torso angle qpos[2], and every state entry after them in range
  kWalker,    ///< z = qpos[1] and the torso angle qpos[2] in range
  kAnt,       ///< every state entry finite and z = qpos[2] in [min, max] (bounds included)
  kHumanoid,  ///< z = qpos[2] in (min, max)
};

/// Whose x the forward reward differentiates.
enum class Forward {
  kRoot,        ///< qpos[0] (Swimmer, Hopper, HalfCheetah, Walker2d)
  kTorso,       ///< the torso body's frame, xpos (Ant)
  kMassCenter,  ///< the centre of mass of all bodies, Σ m_b xipos_b / Σ m_b (Humanoid)
};

/// What distinguishes one task: its model and Gymnasium's v4 constants.
struct Task {
  std::string_view id;     ///< "Hopper-v4"
  std::string_view model;  ///< the embedded model file, "hopper.xml"
  /// The model's sizes and its actuators' control range [−ctrl_bound, ctrl_bound], declared so
  /// that registering a task compiles no model (the factory compiles it on first use and checks
  /// them against it).
  int nq = 0, nv = 0, nu = 0, nbody = 0;
  double ctrl_bound = 1.0;
  int frame_skip = 1;
  int excluded_positions = 1;          ///< leading qpos entries the observation leaves out (x; x and y)
  double observation_velocity_clip = 0;  ///< > 0: qvel clipped to ±this in the observation
  bool normal_velocity_noise = false;  ///< qvel noise scale·N(0, 1) instead of U(−scale, scale)
  Health health = Health::kAlways;
  Forward forward = Forward::kRoot;
  /// Humanoid: the observation goes on with cinert, cvel, qfrc_actuator and cfrc_ext.
  bool body_observation = false;
  std::map<std::string, double> params;  ///< the v4 keyword arguments and their defaults
};

/// The spec of `task`: observation qpos[excluded:] then qvel (and Humanoid's body quantities),
/// unbounded; the position indices are the qpos part; the action box is ±ctrl_bound (in float32,
/// as Gymnasium's Box holds the ctrlrange), not clipped by the environment; state qpos then qvel;
/// 1000 steps.
[[nodiscard]] env::EnvSpec task_spec(const Task& task);

/// Throws std::runtime_error if `model` does not have the sizes and control range `task` declares.
void check_model(const Task& task, const mjModel& model);

class LocomotionEnv final : public env::CustomEnv {
 public:
  LocomotionEnv(const Task& task, std::shared_ptr<const mjModel> model, const env::EnvSpec& spec,
                const env::Options& options);
  LocomotionEnv(const LocomotionEnv& other);
  LocomotionEnv& operator=(const LocomotionEnv&) = delete;
  [[nodiscard]] std::unique_ptr<Env> clone() const override { return std::make_unique<LocomotionEnv>(*this); }

  /// The simulator's model and data (tests read the reward terms' inputs from them).
  [[nodiscard]] const mjModel* model() const noexcept { return model_.get(); }
  [[nodiscard]] const mjData& data() const noexcept { return *data_; }
  /// Whether the current state is healthy (always true for a task without a healthy check).
  [[nodiscard]] bool is_healthy() const noexcept;

 protected:
  void reset_state(rng::Stream& rng, std::span<double> state) override;
  env::Transition transition(std::span<double> state, std::span<const double> action, rng::Stream& rng) override;
  void observe(std::span<const double> state, std::span<double> observation, rng::Stream& rng) override;
  void load_state(std::span<const double> state) override;

 private:
  void store_state(std::span<double> state) const noexcept;
  [[nodiscard]] double forward_x() const noexcept;

  const Task* task_;
  std::shared_ptr<const mjModel> model_;
  DataPtr data_;
  double dt_;
  int torso_ = -1;  // Forward::kTorso: the torso's body id
  // The task's parameters, read once from the options.
  double forward_weight_, ctrl_weight_, noise_scale_, healthy_reward_ = 0;
  bool terminate_when_unhealthy_ = false;
  double z_min_ = 0, z_max_ = 0, angle_min_ = 0, angle_max_ = 0, state_min_ = 0, state_max_ = 0;
};

}  // namespace spsarl::mujoco::detail
