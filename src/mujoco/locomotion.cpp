// The locomotion tasks of Gymnasium v4 (their constants) and their registration.
#include "spsarl/mujoco/locomotion.hpp"

#include <array>
#include <limits>
#include <mutex>
#include <utility>

#include "locomotion_env.hpp"
#include "spsarl/env/registry.hpp"

namespace spsarl::mujoco {
namespace {

using detail::Forward;
using detail::Health;
using detail::Task;

// Gymnasium's (0.7, inf) for Hopper's z: the parameters must be finite, and no finite z reaches
// the largest double.
constexpr double kNoUpperLimit = std::numeric_limits<double>::max();

const std::array<Task, 6>& tasks() {
  static const std::array<Task, 6> t = {{
      {.id = "Swimmer-v4",
       .model = "swimmer.xml",
       .nq = 5,
       .nv = 5,
       .nu = 2,
       .nbody = 4,
       .frame_skip = 4,
       .excluded_positions = 2,
       .params = {{"forward_reward_weight", 1.0}, {"ctrl_cost_weight", 1e-4}, {"reset_noise_scale", 0.1}}},
      {.id = "Hopper-v4",
       .model = "hopper.xml",
       .nq = 6,
       .nv = 6,
       .nu = 3,
       .nbody = 5,
       .frame_skip = 4,
       .excluded_positions = 1,
       .observation_velocity_clip = 10.0,
       .health = Health::kHopper,
       .params = {{"forward_reward_weight", 1.0},
                  {"ctrl_cost_weight", 1e-3},
                  {"healthy_reward", 1.0},
                  {"terminate_when_unhealthy", 1.0},
                  {"healthy_state_min", -100.0},
                  {"healthy_state_max", 100.0},
                  {"healthy_z_min", 0.7},
                  {"healthy_z_max", kNoUpperLimit},
                  {"healthy_angle_min", -0.2},
                  {"healthy_angle_max", 0.2},
                  {"reset_noise_scale", 5e-3}}},
      {.id = "HalfCheetah-v4",
       .model = "half_cheetah.xml",
       .nq = 9,
       .nv = 9,
       .nu = 6,
       .nbody = 8,
       .frame_skip = 5,
       .excluded_positions = 1,
       .normal_velocity_noise = true,
       .params = {{"forward_reward_weight", 1.0}, {"ctrl_cost_weight", 0.1}, {"reset_noise_scale", 0.1}}},
      {.id = "Walker2d-v4",
       .model = "walker2d.xml",
       .nq = 9,
       .nv = 9,
       .nu = 6,
       .nbody = 8,
       .frame_skip = 4,
       .excluded_positions = 1,
       .observation_velocity_clip = 10.0,
       .health = Health::kWalker,
       .params = {{"forward_reward_weight", 1.0},
                  {"ctrl_cost_weight", 1e-3},
                  {"healthy_reward", 1.0},
                  {"terminate_when_unhealthy", 1.0},
                  {"healthy_z_min", 0.8},
                  {"healthy_z_max", 2.0},
                  {"healthy_angle_min", -1.0},
                  {"healthy_angle_max", 1.0},
                  {"reset_noise_scale", 5e-3}}},
      {.id = "Ant-v4",
       .model = "ant.xml",
       .nq = 15,
       .nv = 14,
       .nu = 8,
       .nbody = 14,
       .frame_skip = 5,
       .excluded_positions = 2,
       .normal_velocity_noise = true,
       .health = Health::kAnt,
       .forward = Forward::kTorso,
       .params = {{"ctrl_cost_weight", 0.5},
                  {"use_contact_forces", 0.0},
                  {"healthy_reward", 1.0},
                  {"terminate_when_unhealthy", 1.0},
                  {"healthy_z_min", 0.2},
                  {"healthy_z_max", 1.0},
                  {"reset_noise_scale", 0.1}}},
      {.id = "Humanoid-v4",
       .model = "humanoid.xml",
       .nq = 24,
       .nv = 23,
       .nu = 17,
       .nbody = 14,
       .ctrl_bound = 0.4,
       .frame_skip = 5,
       .excluded_positions = 2,
       .health = Health::kHumanoid,
       .forward = Forward::kMassCenter,
       .body_observation = true,
       .params = {{"forward_reward_weight", 1.25},
                  {"ctrl_cost_weight", 0.1},
                  {"healthy_reward", 5.0},
                  {"terminate_when_unhealthy", 1.0},
                  {"healthy_z_min", 1.0},
                  {"healthy_z_max", 2.0},
                  {"reset_noise_scale", 1e-2}}},
  }};
  return t;
}

constexpr std::array<std::string_view, 6> kIds = {"Swimmer-v4",  "Hopper-v4", "HalfCheetah-v4",
                                                  "Walker2d-v4", "Ant-v4",    "Humanoid-v4"};

}  // namespace

std::span<const std::string_view> locomotion_ids() noexcept { return kIds; }

std::string_view mujoco_version() noexcept { return mj_versionString(); }

void register_locomotion_envs() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (const Task& task : tasks())
      env::register_env(detail::task_spec(task), [&task](const env::EnvSpec& spec, const env::Options& options) {
        // Compiled on first use (cached for the process), so registering costs no memory and a
        // process that runs a classic-control task compiles no model.
        auto model = detail::load_model(task.model);
        detail::check_model(task, *model);
        return std::make_unique<detail::LocomotionEnv>(task, std::move(model), spec, options);
      });
  });
}

}  // namespace spsarl::mujoco
