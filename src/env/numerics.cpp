// Out-of-line glibc pow for the environments (see numerics.hpp for why it must not be inlined).
#include "spsarl/env/numerics.hpp"

#include <cmath>

namespace spsarl::env::numerics {
namespace {
// volatile: even with LTO the compiler may not assume which function this is, so it cannot
// turn pow(x, 2.0) into x * x.
double (*volatile g_pow)(double, double) = static_cast<double (*)(double, double)>(&std::pow);
}  // namespace

double py_square(double x) noexcept { return g_pow(x, 2.0); }
double py_pow(double x, double y) noexcept { return g_pow(x, y); }

}  // namespace spsarl::env::numerics
