// The config layer (CMake target spsarl::config): the TOML run config: loading, validation and the
// key table. Includes every public header of include/spsarl/config/ (CTest package.umbrella_headers
// keeps the list whole).
#pragma once

#include "spsarl/config/config.hpp"
