// EnvSpec::return_range: checked at registration, and what env::declared_return_range (and so
// the run log's env_return_min/max) reports for a custom and a built-in environment.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <limits>
#include <stdexcept>
#include <utility>

#include "spsarl/env/registry.hpp"
#include "spsarl/env/spec.hpp"
#include "wide_env.hpp"

namespace spsarl::env {
namespace {

using ::testing::HasSubstr;
using testing::WideEnv;

EnvSpec ranged(double low, double high) {
  EnvSpec s = WideEnv::spec(false, "WideRanged-v0");
  s.return_range = ReturnRange{low, high};
  return s;
}

TEST(ReturnRange, IsOptionalAndMustBeAFiniteInterval) {
  EXPECT_NO_THROW(validate(WideEnv::spec(false)));  // none declared
  EXPECT_NO_THROW(validate(ranged(-200.0, 0.0)));
  const double inf = std::numeric_limits<double>::infinity();
  const std::initializer_list<std::pair<double, double>> bad = {
      {0.0, 0.0}, {1.0, -1.0}, {-inf, 0.0}, {0.0, std::nan("")}};
  for (const auto& [low, high] : bad) {
    try {
      validate(ranged(low, high));
      ADD_FAILURE() << "accepted [" << low << ", " << high << "]";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("'WideRanged-v0': return_range must be finite with low < high"));
    }
  }
}

TEST(ReturnRange, DeclaredByACustomEnvOnly) {
  const WideEnv custom(ranged(-200.0, 0.0), {});
  const auto r = declared_return_range(custom);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->low, -200.0);
  EXPECT_EQ(r->high, 0.0);
  EXPECT_TRUE(spec_of(custom).return_range.has_value());
  EXPECT_FALSE(declared_return_range(WideEnv(WideEnv::spec(false), {})).has_value());
  EXPECT_FALSE(declared_return_range(*make("Acrobot-v1")).has_value());  // the scripts know built-ins
}

}  // namespace
}  // namespace spsarl::env
