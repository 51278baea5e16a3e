// collective_latency: the per-iteration cost of spsarl's MPI protocol with no episodes in it:
// the root's 24-byte key broadcast, then the all-gather of 16 bytes per work item with known
// counts (src/dist/mpi_evaluator.cpp), through the same dist::Communicator calls.
// Prints one JSON line from rank 0: ranks, items per rank, median and p90 microseconds.
// usage: mpirun -np P collective_latency [ITEMS_PER_RANK=1] [REPETITIONS=2000]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "spsarl/dist/mpi_session.hpp"

int main(int argc, char** argv) {
  spsarl::dist::Session session(argc, argv);
  spsarl::dist::Communicator world = session.world();
  const int per_rank = argc > 1 ? std::atoi(argv[1]) : 1;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 2000;
  const int p = world.size();
  unsigned char key[24] = {};
  std::vector<unsigned char> mine(static_cast<std::size_t>(16 * per_rank), 1), all;
  std::vector<std::size_t> counts(static_cast<std::size_t>(p), mine.size());
  std::vector<double> us;
  for (int r = 0; r < reps + 100; ++r) {  // the first 100 warm the connections up
    world.barrier();
    const auto t0 = std::chrono::steady_clock::now();
    world.broadcast(key, sizeof key, 0);
    world.allgatherv_known(mine.data(), counts, all);
    const double t = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
    if (r >= 100) us.push_back(t);
  }
  // The slowest rank's time is the iteration's: take the max over ranks of each median.
  std::sort(us.begin(), us.end());
  const std::vector<double> med = world.allgather(us[us.size() / 2]);
  const std::vector<double> p90 = world.allgather(us[us.size() * 9 / 10]);
  if (world.rank() == 0)
    std::printf("{\"ranks\": %d, \"items_per_rank\": %d, \"median_us\": %.3f, \"p90_us\": %.3f, \"bytes_per_rank\": %zu}\n",
                p, per_rank, *std::max_element(med.begin(), med.end()), *std::max_element(p90.begin(), p90.end()),
                mine.size());
  return 0;
}
