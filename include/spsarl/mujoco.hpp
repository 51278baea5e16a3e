// The mujoco layer (CMake target spsarl::mujoco, built when Debian's libmujoco-dev is found):
// Gymnasium's MuJoCo locomotion tasks. Includes every public header of include/spsarl/mujoco/
// (CTest package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/mujoco/locomotion.hpp"
