// The optim layer (CMake target spsarl::optim): SPSA as ask/tell, its gains and block layouts, and
// the Adam and RMSprop steps. Includes every public header of include/spsarl/optim/ (CTest
// package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/optim/adam.hpp"
#include "spsarl/optim/blocks.hpp"
#include "spsarl/optim/gains.hpp"
#include "spsarl/optim/plateau_escape.hpp"
#include "spsarl/optim/rmsprop.hpp"
#include "spsarl/optim/spsa.hpp"
