// The check layer (CMake target spsarl::check): replaying Gymnasium reference trajectories and
// comparing them. Includes every public header of include/spsarl/check/ (CTest
// package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/check/reference_check.hpp"
