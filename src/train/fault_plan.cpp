// Reads the SPSARL_TEST_* fault-injection variables once.
#include "train/fault_plan.hpp"

#include <cstdlib>
#include <string_view>

namespace spsarl::train {
namespace {

std::optional<std::int64_t> env_int(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr) return std::nullopt;
  return std::atoll(v);
}

FaultPlan read_plan() {
  FaultPlan p;
  p.nan_at = env_int("SPSARL_TEST_NAN_AT");
  if (const auto r = env_int("SPSARL_TEST_FAIL_RANK")) p.fail_rank = static_cast<int>(*r);
  p.fail_at = env_int("SPSARL_TEST_FAIL_AT").value_or(-1);
  const char* mode = std::getenv("SPSARL_TEST_FAIL_MODE");
  p.fail_by_kill = mode != nullptr && std::string_view(mode) == "kill";
  if (const auto r = env_int("SPSARL_TEST_DIVERGE_RANK")) p.diverge_rank = static_cast<int>(*r);
  p.diverge_at = env_int("SPSARL_TEST_DIVERGE_AT").value_or(0);
  return p;
}

}  // namespace

const FaultPlan& FaultPlan::from_environment() {
  static const FaultPlan plan = read_plan();
  return plan;
}

}  // namespace spsarl::train
