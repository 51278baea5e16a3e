// spsarl._core: the C++ half of the Python package (the rest is src/python/spsarl/*.py).
#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "spsarl/build_info.hpp"
#include "spsarl/version.hpp"

#ifdef SPSARL_HAVE_MUJOCO
#include "spsarl/mujoco/locomotion.hpp"
#endif

PYBIND11_MODULE(_core, m) {
  m.doc() = "spsarl's C++ core: environments, trained policies and training (use the spsarl package)";
  pybind11::register_exception<spsarl::python::PolicyDiverged>(m, "PolicyDiverged", PyExc_ArithmeticError);
  m.attr("__version__") = spsarl::kVersion;
  m.attr("build_info") = spsarl::version_text();
#ifdef SPSARL_HAVE_MUJOCO
  spsarl::mujoco::register_locomotion_envs();  // Hopper-v4 and the others, as in the spsarl executable
#endif
  spsarl::python::bind_env(m);
  spsarl::python::bind_policy(m);
  spsarl::python::bind_train(m);
}
