// The step, reset, observation and healthy check of locomotion_env.hpp.
#include "locomotion_env.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace spsarl::mujoco::detail {

env::EnvSpec task_spec(const Task& task) {
  env::EnvSpec s;
  s.id = std::string(task.id);
  s.params = task.params;
  const int n_pos = task.nq - task.excluded_positions;
  int n_obs = n_pos + task.nv;
  if (task.body_observation) n_obs += task.nbody * 10 + task.nbody * 6 + task.nv + task.nbody * 6;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  s.observation_low.assign(static_cast<std::size_t>(n_obs), -kInf);
  s.observation_high.assign(static_cast<std::size_t>(n_obs), kInf);
  for (int i = 0; i < n_pos; ++i) s.position_indices.push_back(i);
  s.action_low.assign(static_cast<std::size_t>(task.nu), static_cast<float>(-task.ctrl_bound));
  s.action_high.assign(static_cast<std::size_t>(task.nu), static_cast<float>(task.ctrl_bound));
  s.clip_actions = false;
  s.state_dim = task.nq + task.nv;
  s.max_episode_steps = 1000;
  return s;
}

void check_model(const Task& task, const mjModel& m) {
  bool ok = m.nq == task.nq && m.nv == task.nv && m.nu == task.nu && m.nbody == task.nbody;
  for (int a = 0; ok && a < m.nu; ++a)
    ok = m.actuator_ctrllimited[a] && m.actuator_ctrlrange[2 * a] == -task.ctrl_bound &&
         m.actuator_ctrlrange[2 * a + 1] == task.ctrl_bound;
  if (!ok)
    throw std::runtime_error("mujoco: " + std::string(task.model) + " has nq " + std::to_string(m.nq) + ", nv " +
                             std::to_string(m.nv) + ", nu " + std::to_string(m.nu) + ", nbody " +
                             std::to_string(m.nbody) + " or a control range other than " + std::string(task.id) +
                             " declares");
}

LocomotionEnv::LocomotionEnv(const Task& task, std::shared_ptr<const mjModel> model, const env::EnvSpec& spec,
                             const env::Options& options)
    : CustomEnv(spec, options),
      task_(&task),
      model_(std::move(model)),
      data_(mj_makeData(model_.get())),
      dt_(model_->opt.timestep * task.frame_skip),
      // Ant-v4 has no forward_reward_weight: its forward reward is the x velocity itself.
      forward_weight_(task.params.contains("forward_reward_weight") ? options.param("forward_reward_weight") : 1.0),
      ctrl_weight_(options.param("ctrl_cost_weight")),
      noise_scale_(options.param("reset_noise_scale")) {
  if (!data_) throw std::runtime_error("mujoco: cannot allocate the data of " + std::string(task.id));
  if (task.health != Health::kAlways) {
    healthy_reward_ = options.param("healthy_reward");
    terminate_when_unhealthy_ = options.param("terminate_when_unhealthy") != 0.0;
    z_min_ = options.param("healthy_z_min"), z_max_ = options.param("healthy_z_max");
  }
  if (task.health == Health::kHopper || task.health == Health::kWalker)
    angle_min_ = options.param("healthy_angle_min"), angle_max_ = options.param("healthy_angle_max");
  if (task.health == Health::kHopper)
    state_min_ = options.param("healthy_state_min"), state_max_ = options.param("healthy_state_max");
  if (task.params.contains("use_contact_forces") && options.param("use_contact_forces") != 0.0)
    throw std::invalid_argument(std::string(task.id) +
                                ": use_contact_forces = 1 is not supported (it adds 84 observation components, and "
                                "an environment's observation size is fixed by its spec)");
  if (task.forward == Forward::kTorso) {
    torso_ = mj_name2id(model_.get(), mjOBJ_BODY, "torso");
    if (torso_ < 0) throw std::runtime_error(std::string(task.id) + ": the model has no body 'torso'");
  }
}

LocomotionEnv::LocomotionEnv(const LocomotionEnv& other)
    : CustomEnv(other),
      task_(other.task_),
      model_(other.model_),
      data_(mj_makeData(model_.get())),
      dt_(other.dt_),
      torso_(other.torso_),
      forward_weight_(other.forward_weight_),
      ctrl_weight_(other.ctrl_weight_),
      noise_scale_(other.noise_scale_),
      healthy_reward_(other.healthy_reward_),
      terminate_when_unhealthy_(other.terminate_when_unhealthy_),
      z_min_(other.z_min_),
      z_max_(other.z_max_),
      angle_min_(other.angle_min_),
      angle_max_(other.angle_max_),
      state_min_(other.state_min_),
      state_max_(other.state_max_) {
  if (!data_) throw std::runtime_error("mujoco: cannot allocate the data of " + std::string(task_->id));
  mj_copyData(data_.get(), model_.get(), other.data_.get());
}

bool LocomotionEnv::is_healthy() const noexcept {
  const mjData& d = *data_;
  const mjModel& m = *model_;
  switch (task_->health) {
    case Health::kAlways: return true;
    case Health::kAnt: {
      for (int i = 0; i < m.nq; ++i)
        if (!std::isfinite(d.qpos[i])) return false;
      for (int i = 0; i < m.nv; ++i)
        if (!std::isfinite(d.qvel[i])) return false;
      return z_min_ <= d.qpos[2] && d.qpos[2] <= z_max_;
    }
    case Health::kHumanoid: return z_min_ < d.qpos[2] && d.qpos[2] < z_max_;
    case Health::kHopper:
    case Health::kWalker: break;
  }
  const double z = d.qpos[1], angle = d.qpos[2];
  bool healthy = z_min_ < z && z < z_max_ && angle_min_ < angle && angle < angle_max_;
  if (task_->health == Health::kHopper) {
    // Gymnasium's state_vector()[2:]: qpos after x and z, then all of qvel.
    for (int i = 2; i < m.nq; ++i) healthy = healthy && state_min_ < d.qpos[i] && d.qpos[i] < state_max_;
    for (int i = 0; i < m.nv; ++i) healthy = healthy && state_min_ < d.qvel[i] && d.qvel[i] < state_max_;
  }
  return healthy;
}

double LocomotionEnv::forward_x() const noexcept {
  const mjData& d = *data_;
  const mjModel& m = *model_;
  switch (task_->forward) {
    case Forward::kRoot: return d.qpos[0];
    case Forward::kTorso: return d.xpos[3 * torso_];
    case Forward::kMassCenter: {
      // Σ m_b x_b / Σ m_b, both sums in body order (NumPy's einsum and sum may round differently
      // in the last bit).
      double num = 0.0, mass = 0.0;
      for (int b = 0; b < m.nbody; ++b) num += m.body_mass[b] * d.xipos[3 * b];
      for (int b = 0; b < m.nbody; ++b) mass += m.body_mass[b];
      return num / mass;
    }
  }
  return d.qpos[0];
}

void LocomotionEnv::store_state(std::span<double> state) const noexcept {
  std::copy(data_->qpos, data_->qpos + model_->nq, state.begin());
  std::copy(data_->qvel, data_->qvel + model_->nv, state.begin() + model_->nq);
}

// Gymnasium's reset: mj_resetData, then qpos = qpos0 + U(−s, s) per entry and qvel = U(−s, s)
// (HalfCheetah: s·N(0, 1)), all of qpos's draws before qvel's, then mj_forward.
void LocomotionEnv::reset_state(rng::Stream& rng, std::span<double> state) {
  const mjModel& m = *model_;
  mjData& d = *data_;
  mj_resetData(&m, &d);
  const double s = noise_scale_;
  for (int i = 0; i < m.nq; ++i) d.qpos[i] = m.qpos0[i] + rng.uniform(-s, s);
  for (int i = 0; i < m.nv; ++i) d.qvel[i] = task_->normal_velocity_noise ? s * rng.normal() : rng.uniform(-s, s);
  mj_forward(&m, &d);
  store_state(state);
}

void LocomotionEnv::load_state(std::span<const double> state) {
  const mjModel& m = *model_;
  std::copy(state.begin(), state.begin() + m.nq, data_->qpos);
  std::copy(state.begin() + m.nq, state.end(), data_->qvel);
  mj_forward(&m, data_.get());
}

env::Transition LocomotionEnv::transition(std::span<double> state, std::span<const double> action,
                                          rng::Stream& /*rng*/) {
  const mjModel& m = *model_;
  mjData& d = *data_;
  const double x_before = forward_x();
  std::copy(action.begin(), action.end(), d.ctrl);  // MuJoCo clamps to ctrlrange itself
  for (int k = 0; k < task_->frame_skip; ++k) mj_step(&m, &d);
  mj_rnePostConstraint(&m, &d);
  const double x_velocity = (forward_x() - x_before) / dt_;
  // Σ a² in order. NumPy's np.sum is a pairwise sum from 8 entries (Ant, Humanoid), which can
  // round differently in the last bit.
  double squares = 0.0;
  for (const double a : action) squares += a * a;
  const double ctrl_cost = ctrl_weight_ * squares;
  const double forward_reward = forward_weight_ * x_velocity;
  store_state(state);
  if (task_->health == Health::kAlways) return {.reward = forward_reward - ctrl_cost, .terminated = false};
  const bool healthy = is_healthy();
  const double healthy_reward = (healthy || terminate_when_unhealthy_ ? 1.0 : 0.0) * healthy_reward_;
  return {.reward = (forward_reward + healthy_reward) - ctrl_cost,
          .terminated = terminate_when_unhealthy_ && !healthy};
}

void LocomotionEnv::observe(std::span<const double> /*state*/, std::span<double> observation, rng::Stream& /*rng*/) {
  const mjModel& m = *model_;
  const mjData& d = *data_;
  const int n_pos = m.nq - task_->excluded_positions;
  std::copy(d.qpos + task_->excluded_positions, d.qpos + m.nq, observation.begin());
  const double clip = task_->observation_velocity_clip;
  for (int i = 0; i < m.nv; ++i)
    observation[static_cast<std::size_t>(n_pos + i)] = clip > 0 ? std::clamp(d.qvel[i], -clip, clip) : d.qvel[i];
  if (!task_->body_observation) return;
  // Humanoid: every body's (the world's included) cinert and cvel, qfrc_actuator, every body's cfrc_ext.
  auto out = observation.begin() + n_pos + m.nv;
  out = std::copy(d.cinert, d.cinert + 10 * m.nbody, out);
  out = std::copy(d.cvel, d.cvel + 6 * m.nbody, out);
  out = std::copy(d.qfrc_actuator, d.qfrc_actuator + m.nv, out);
  std::copy(d.cfrc_ext, d.cfrc_ext + 6 * m.nbody, out);
}

}  // namespace spsarl::mujoco::detail
