// The run layer (CMake target spsarl::run): the run layer: sessions, resume, observers, sweeps,
// evaluate and the algorithm factory. Includes every public header of include/spsarl/run/ (CTest
// package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/run/config_from_log.hpp"
#include "spsarl/run/evaluate.hpp"
#include "spsarl/run/file_size_guard.hpp"
#include "spsarl/run/make_algorithm.hpp"
#include "spsarl/run/observers.hpp"
#include "spsarl/run/options.hpp"
#include "spsarl/run/provenance.hpp"
#include "spsarl/run/run_session.hpp"
#include "spsarl/run/signals.hpp"
#include "spsarl/run/sweep.hpp"
