// The policy layer (CMake target spsarl::policy): the policy types (ESN, deep ESN, GRU, LSTM, MLP,
// linear), their heads and rollouts. Includes every public header of include/spsarl/policy/ (CTest
// package.umbrella_headers keeps the list whole).
#pragma once

#include "spsarl/policy/core.hpp"
#include "spsarl/policy/esn.hpp"
#include "spsarl/policy/esn_reference.hpp"
#include "spsarl/policy/head.hpp"
#include "spsarl/policy/linear_readout.hpp"
#include "spsarl/policy/policy_type.hpp"
#include "spsarl/policy/rollout.hpp"
