// The fixed order of a batch's work items.
#include "spsarl/train/work_item.hpp"

namespace spsarl::train {

void make_batch(std::vector<WorkItem>& items, std::int64_t eval_of, int evaluation_episodes,
                std::int64_t perturb_k, int directions, int episodes) {
  items.clear();  // keeps the capacity: the trainer's loop allocates on its first batch only
  if (eval_of >= 0)
    for (int e = 0; e < evaluation_episodes; ++e)
      items.push_back({.iteration = eval_of, .direction = 0, .sign = Sign::kEvaluation, .episode = e});
  if (perturb_k >= 0)
    for (int j = 0; j < directions; ++j)
      for (int e = 0; e < episodes; ++e)
        for (Sign s : {Sign::kPlus, Sign::kMinus})
          items.push_back({.iteration = perturb_k, .direction = j, .sign = s, .episode = e});
}

std::vector<WorkItem> make_batch(std::int64_t eval_of, int evaluation_episodes,
                                 std::int64_t perturb_k, int directions, int episodes) {
  std::vector<WorkItem> items;
  make_batch(items, eval_of, evaluation_episodes, perturb_k, directions, episodes);
  return items;
}

}  // namespace spsarl::train
