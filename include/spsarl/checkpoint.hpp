// The checkpoint layer (CMake target spsarl::checkpoint): checkpoints (no Boost type in any
// header). Includes every public header of include/spsarl/checkpoint/ (CTest
// package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/checkpoint/checkpoint.hpp"
