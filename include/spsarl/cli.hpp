// The cli layer (CMake target spsarl::cli): the whole spsarl command line as one call, for programs
// that add environments. Includes every public header of include/spsarl/cli/ (CTest
// package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/cli/cli.hpp"
