// Test-only fault injection (train::FaultPlan, from the SPSARL_TEST_* variables) as a decorator
// around the evaluator SPSA runs on, so the failure paths can be tested end to end while the
// production evaluators know nothing about faults. Private to src/run: RunSession passes it to
// make_algorithm when it assembles a run.
#pragma once

#include "spsarl/run/make_algorithm.hpp"
#include "train/fault_plan.hpp"

namespace spsarl::run::detail {

/// The decorator for `plan` (nothing when the plan injects nothing, so a production run is
/// assembled exactly as without it):
/// - nan_at: the first θ⁺ return of that iteration becomes NaN (every rank alike);
/// - fail_rank/fail_at (MPI only): that rank throws, or raises SIGKILL, at that iteration, just
///   before the iteration's key exchange;
/// - diverge_rank/diverge_at (MPI only): from that iteration on, that rank hands a θ with one
///   flipped bit to the first replica check, which then fails naming the rank, as a replica that
///   drifted would. Only the check's batch gets that θ, and the check stops the run before any
///   of its episodes, so no return ever comes from the drifted θ.
[[nodiscard]] WrapEvaluator fault_injection(const train::FaultPlan& plan);

}  // namespace spsarl::run::detail
