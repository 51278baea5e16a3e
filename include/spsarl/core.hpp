// The core layer (CMake target spsarl::core): shared value types and small utilities: hashes,
// return statistics, enum name tables, files. Includes every public header of include/spsarl/core/
// (CTest package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/build_info.hpp"
#include "spsarl/core/best_theta.hpp"
#include "spsarl/core/enum_names.hpp"
#include "spsarl/core/exception_text.hpp"
#include "spsarl/core/hash.hpp"
#include "spsarl/core/iteration_stats.hpp"
#include "spsarl/core/owner_lock.hpp"
#include "spsarl/core/return_stats.hpp"
#include "spsarl/core/run_identity.hpp"
#include "spsarl/core/temp_file.hpp"
#include "spsarl/core/utc_time.hpp"
