// θ_best, the best-evaluated θ of a run so far: what the checkpoint carries across a resume and
// the run log stores as `theta_best` (experiments/METHOD.md#the-best-θ-of-a-run).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>

namespace spsarl::io {

/// θ_best is the θ_{k+1} whose evaluation return (the `eval_return` logged with iteration k, the
/// evaluation episodes of θ_{k+1}) is the highest of the iterations considered; ties keep the
/// earliest, and a NaN return never counts.
struct BestTheta {
  /// The first iteration considered: 0, or the iteration a run resumed at from a checkpoint
  /// written before spsarl tracked θ_best (the θ of earlier iterations is unknown).
  std::int64_t first_iteration = 0;
  /// Iterations first_iteration .. next_iteration - 1 have been considered.
  std::int64_t next_iteration = 0;
  /// k of the best row; -1 while none of the iterations considered had a non-NaN return.
  std::int64_t iteration = -1;
  double eval_return = std::numeric_limits<double>::quiet_NaN();
  /// θ_{iteration + 1} (only meaningful when found()).
  Eigen::VectorXd theta;
  /// With observation normalisation: the statistics (env::ObservationStats's record: count,
  /// means, M2) that standardised the inputs of θ_best's evaluation episodes, part of the policy
  /// as much as θ is. Empty without normalisation, or when a run's θ_best was found by an spsarl
  /// that did not keep them.
  Eigen::VectorXd observation_stats;

  [[nodiscard]] bool found() const noexcept { return iteration >= 0; }
};

}  // namespace spsarl::io
