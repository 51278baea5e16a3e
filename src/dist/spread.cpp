// Round-robin items with variable-length results: each rank packs [length, values...] per item.
#include "dist/spread.hpp"

#include <cstdint>
#include <cstring>
#include <exception>
#include <limits>
#include <stdexcept>
#include <string>

namespace spsarl::dist {

std::vector<std::vector<double>> spread_items(Communicator& comm, std::size_t n,
                                              const std::function<std::vector<double>(std::size_t)>& run) {
  const auto p = static_cast<std::size_t>(comm.size()), me = static_cast<std::size_t>(comm.rank());
  std::vector<double> mine;
  try {
    for (std::size_t i = me; i < n; i += p) {
      const std::vector<double> r = run(i);
      mine.push_back(static_cast<double>(r.size()));  // exact: a result has far fewer than 2^53 values
      mine.insert(mine.end(), r.begin(), r.end());
    }
  } catch (const std::exception& e) {
    abort_job(e.what());
  }
  const std::vector<std::uint64_t> sizes = comm.allgather(static_cast<std::uint64_t>(mine.size() * sizeof(double)));
  std::vector<std::size_t> counts(sizes.begin(), sizes.end());
  std::uint64_t total = 0;
  for (const std::uint64_t b : sizes) total += b;
  // MPI counts are int: every rank sees the same sizes, so all of them refuse together.
  if (total > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    throw std::runtime_error("the results of " + std::to_string(n) + " items (" + std::to_string(total) +
                             " bytes) exceed the 2 GiB one gather can carry");
  std::vector<unsigned char> all;
  comm.allgatherv_known(mine.data(), counts, all);
  std::vector<std::vector<double>> out(n);
  std::size_t offset = 0;  // in bytes
  for (std::size_t r = 0; r < p; ++r) {
    for (std::size_t i = r; i < n; i += p) {
      double len = 0.0;
      std::memcpy(&len, all.data() + offset, sizeof len);
      offset += sizeof len;
      std::vector<double>& v = out[i];
      v.resize(static_cast<std::size_t>(len));
      if (!v.empty()) std::memcpy(v.data(), all.data() + offset, v.size() * sizeof(double));
      offset += v.size() * sizeof(double);
    }
  }
  return out;
}

}  // namespace spsarl::dist
