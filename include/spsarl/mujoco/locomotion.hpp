// Gymnasium's MuJoCo locomotion tasks, with v4 semantics on MuJoCo 2.2.2 (Debian's libmujoco-dev):
// Swimmer-v4, Hopper-v4, HalfCheetah-v4, Walker2d-v4, Ant-v4 and Humanoid-v4 (docs/locomotion.md).
//
// Each is an env::CustomEnv on Gymnasium's model file (embedded in the library, shipped with its
// licence in src/mujoco/assets/), with Gymnasium's frame skip, observation, reward terms, healthy
// ranges, termination and 1000-step TimeLimit. The v4 keyword arguments are `[env.params]` keys.
// The reset noise is drawn from spsarl's keyed stream of the reset seed, not NumPy's, so a seed
// gives other episodes than in Gymnasium, but the same ones on every rank and after a resume.
#pragma once

#include <span>
#include <string_view>

namespace spsarl::mujoco {

/// The ids register_locomotion_envs adds.
[[nodiscard]] std::span<const std::string_view> locomotion_ids() noexcept;

/// Registers every locomotion task with env::register_env (once per process; later calls do
/// nothing). A task's model is compiled when the first instance is made, and that throws
/// std::runtime_error if MuJoCo refuses the model.
void register_locomotion_envs();

/// MuJoCo's version, as mj_versionString() gives it ("2.2.2").
[[nodiscard]] std::string_view mujoco_version() noexcept;

}  // namespace spsarl::mujoco
