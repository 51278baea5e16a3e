// One row of a run's learning curve: what the training loop reports after each iteration and
// what the run log stores, field for field (src/runlog), so the two cannot drift apart.
#pragma once

#include <cstdint>

namespace spsarl {

struct IterationStats {
  std::int64_t iteration = 0;
  double l_k = 0.0;          ///< step size (gain) of iteration k
  double c_k = 0.0;          ///< perturbation size of iteration k
  double f_plus = 0.0;       ///< mean F(θ⁺) over directions and episodes
  double f_minus = 0.0;      ///< mean F(θ⁻)
  double eval_return = 0.0;  ///< mean return of θ_{k+1}'s evaluation episodes
  std::int64_t eval_steps = 0;
  std::int64_t episode_steps = 0;  ///< all environment steps spent on iteration k
  double wall_time = 0.0;          ///< seconds since the run started (a resume continues it)
  std::int32_t active_block = -1;  ///< index of the block perturbed, -1 = all
  double gradient_norm = 0.0;      ///< norm of the gradient estimate
  friend bool operator==(const IterationStats&, const IterationStats&) = default;
};

}  // namespace spsarl
