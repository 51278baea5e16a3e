// The train layer (CMake target spsarl::train): the SPSA trainer loop, work items, episode runners
// and the serial evaluator. Includes every public header of include/spsarl/train/ (CTest
// package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/train/algorithm.hpp"
#include "spsarl/train/episode_runner.hpp"
#include "spsarl/train/evaluator.hpp"
#include "spsarl/train/memory_estimate.hpp"
#include "spsarl/train/policy_evaluator.hpp"
#include "spsarl/train/task_setup.hpp"
#include "spsarl/train/trainer.hpp"
#include "spsarl/train/work_item.hpp"
