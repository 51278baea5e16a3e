// Work items: the unit of evaluation that an evaluator (serial or MPI) runs and returns.
//
// An item is (iteration k, direction j, sign, episode e): one episode of θ_k + c_k δ_{k,j}
// (sign kPlus), θ_k − c_k δ_{k,j} (kMinus), or of θ_{k+1} (kEvaluation). Every random number the
// episode uses is keyed by these coordinates, so whoever runs it gets the same result.
#pragma once

#include <cstdint>
#include <vector>

namespace spsarl::train {

enum class Sign : std::int32_t { kPlus = 0, kMinus = 1, kEvaluation = 2 };

struct WorkItem {
  std::int64_t iteration = 0;
  std::int32_t direction = 0;
  Sign sign = Sign::kPlus;
  std::int32_t episode = 0;
};

/// What an episode returns: the only data that crosses the network besides the seeds.
struct EpisodeOutcome {
  double total_reward = 0.0;
  std::int64_t steps = 0;
};

/// Fills `items` (cleared first, its capacity reused) with the items of one evaluator call, in the order results are accumulated: the evaluation
/// episodes of θ_k that close iteration k−1 (if `eval_of` ≥ 0), then for each direction j and
/// episode e the pair (+, −). Order is fixed so results never depend on who ran what.
void make_batch(std::vector<WorkItem>& items, std::int64_t eval_of, int evaluation_episodes,
                std::int64_t perturb_k, int directions, int episodes);

/// The same batch as a new vector (for one-off callers; a loop should reuse one vector).
std::vector<WorkItem> make_batch(std::int64_t eval_of, int evaluation_episodes,
                                 std::int64_t perturb_k, int directions, int episodes);

}  // namespace spsarl::train
