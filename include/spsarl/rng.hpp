// The rng layer (CMake target spsarl::rng): the keyed counter-based generator (Random123): every
// random draw of a run. Includes every public header of include/spsarl/rng/ (CTest
// package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/rng/keyed.hpp"
