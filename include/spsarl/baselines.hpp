// The baselines layer (CMake target spsarl::baselines): the ESN Q-learning, SARSA and actor-critic
// baselines. Includes every public header of include/spsarl/baselines/ (CTest
// package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/baselines/actor_critic.hpp"
#include "spsarl/baselines/actor_critic_algorithm.hpp"
#include "spsarl/baselines/episodic_loop.hpp"
#include "spsarl/baselines/esn_task.hpp"
#include "spsarl/baselines/policy_theta.hpp"
#include "spsarl/baselines/td.hpp"
#include "spsarl/baselines/td_algorithm.hpp"
