// The dist layer (CMake target spsarl::dist): the MPI evaluator and session (no MPI type in any
// header). Includes every public header of include/spsarl/dist/ (CTest package.umbrella_headers
// keeps the list whole).
#pragma once

#include "spsarl/dist/mpi_evaluator.hpp"
#include "spsarl/dist/mpi_session.hpp"
