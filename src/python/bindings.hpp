// The parts of spsarl._core (module.cpp puts them together).
#pragma once

#include <pybind11/pybind11.h>

#include <stdexcept>

namespace spsarl::python {

/// A policy's ESN output is not finite (raised to Python as spsarl.PolicyDiverged).
class PolicyDiverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void bind_env(pybind11::module_& m);     ///< built-in environments, evaluation seeds
void bind_policy(pybind11::module_& m);  ///< Policy
void bind_train(pybind11::module_& m);   ///< train, register_env

}  // namespace spsarl::python
