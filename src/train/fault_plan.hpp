// Test-only fault injection, read once per process from SPSARL_TEST_* environment variables,
// so the failure paths (a NaN return, a rank that throws or dies, a drifting replica) can be
// tested end to end without a broken config. Production runs leave every field unset.
#pragma once

#include <cstdint>
#include <optional>

namespace spsarl::train {

struct FaultPlan {
  /// SPSARL_TEST_NAN_AT=k: the first θ⁺ return of iteration k becomes NaN.
  std::optional<std::int64_t> nan_at;
  /// SPSARL_TEST_FAIL_RANK=r SPSARL_TEST_FAIL_AT=k [SPSARL_TEST_FAIL_MODE=kill]: rank r throws
  /// (or raises SIGKILL) at iteration k.
  std::optional<int> fail_rank;
  std::int64_t fail_at = -1;
  bool fail_by_kill = false;
  /// SPSARL_TEST_DIVERGE_RANK=r SPSARL_TEST_DIVERGE_AT=k: from iteration k on, rank r reports
  /// the hash of a θ with one flipped bit, as a replica that drifted would.
  std::optional<int> diverge_rank;
  std::int64_t diverge_at = 0;

  /// The plan of this process's environment (read on the first call, then cached).
  static const FaultPlan& from_environment();
};

}  // namespace spsarl::train
