// Independent items spread over the ranks of a communicator (`spsarl evaluate`'s episodes):
// item i runs on rank i mod P, and every rank gets every item's result in item order, so what
// is computed from the results never depends on the rank count.
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

#include "spsarl/dist/mpi_session.hpp"

namespace spsarl::dist {

/// Runs `run(i)` for this rank's items of 0 .. n-1 and all-gathers the results (any length each;
/// one count exchange, then one all-gather). Collective: every rank of `comm` calls it with the
/// same n. An exception in `run` aborts the job (the other ranks would wait in the gather).
[[nodiscard]] std::vector<std::vector<double>> spread_items(Communicator& comm, std::size_t n,
                                                            const std::function<std::vector<double>(std::size_t)>& run);

}  // namespace spsarl::dist
