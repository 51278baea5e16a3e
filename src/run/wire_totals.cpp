// Wire and load-balance totals across the sessions of a run.
#include "wire_totals.hpp"

#include <algorithm>
#include <cmath>

namespace spsarl::run::detail {
namespace {

double number(const io::RunContents& log, const char* key) {
  const auto it = log.number_attributes.find(key);
  return it == log.number_attributes.end() ? 0.0 : it->second;
}

std::vector<double> vector(const io::RunContents& log, const char* key) {
  const auto it = log.vectors.find(key);
  return it == log.vectors.end() ? std::vector<double>{} : it->second;
}

void add_per_rank(std::vector<double>& total, const std::vector<std::uint64_t>& now) {
  if (total.size() < now.size()) total.resize(now.size(), 0.0);
  for (std::size_t r = 0; r < now.size(); ++r) total[r] += static_cast<double>(now[r]);
}

// Counts are summed as doubles (exact below 2^53) and stored as the integers they are.
std::int64_t count(double v) { return static_cast<std::int64_t>(std::llround(v)); }
std::vector<std::int64_t> counts(const std::vector<double>& v) {
  std::vector<std::int64_t> out;
  for (const double x : v) out.push_back(count(x));
  return out;
}

}  // namespace

WireTotals WireTotals::from_log(const io::RunContents& log) {
  WireTotals t;
  // Logs written before the totals existed record only their last segment without its
  // iteration count: those figures cannot be added to, so the totals start afresh.
  if (!log.number_attributes.contains("wire_iterations")) return t;
  t.sent = vector(log, "wire_bytes_sent_per_rank");
  t.received = vector(log, "wire_bytes_received_per_rank");
  t.iterations = number(log, "wire_iterations");
  t.static_makespan = number(log, "load_makespan_static_steps");
  t.ideal_makespan = number(log, "load_makespan_ideal_steps");
  t.dynamic_makespan = number(log, "load_makespan_dynamic_estimate_steps");
  // Logs from before run.mpi_schedule ran every session under the static split.
  t.measured_makespan = log.number_attributes.contains("load_makespan_measured_steps")
                            ? number(log, "load_makespan_measured_steps")
                            : t.static_makespan;
  return t;
}

void WireTotals::add(const std::vector<std::uint64_t>& sent_now, const std::vector<std::uint64_t>& received_now,
                     std::int64_t iterations_now, const dist::BalanceStats& balance) {
  add_per_rank(sent, sent_now);
  add_per_rank(received, received_now);
  iterations += static_cast<double>(iterations_now);
  static_makespan += balance.static_makespan;
  ideal_makespan += balance.ideal_makespan;
  dynamic_makespan += balance.greedy_makespan;
  measured_makespan += balance.measured_makespan;
}

double WireTotals::root_bytes_per_iteration() const {
  if (iterations <= 0 || sent.empty()) return 0.0;
  return (sent[0] + received[0]) / iterations;
}

void WireTotals::write(io::RunLog& log, int ranks) const {
  log.write_vector("wire_bytes_sent_per_rank", counts(sent), "bytes", "bytes each rank sent, over all MPI sessions");
  log.write_vector("wire_bytes_received_per_rank", counts(received), "bytes",
                   "bytes each rank received, over all MPI sessions");
  log.set_attribute("wire_root_bytes_per_iteration", root_bytes_per_iteration());
  log.set_attribute("wire_iterations", count(iterations));
  log.set_attribute("mpi_ranks", std::int64_t{ranks});
  log.set_attribute("load_imbalance_static", static_imbalance());
  log.set_attribute("load_imbalance_dynamic_estimate", dynamic_imbalance());
  log.set_attribute("load_makespan_static_steps", count(static_makespan));
  log.set_attribute("load_makespan_ideal_steps", ideal_makespan);  // steps / ranks: a fraction
  log.set_attribute("load_makespan_dynamic_estimate_steps", count(dynamic_makespan));
  log.set_attribute("load_imbalance_measured", measured_imbalance());
  log.set_attribute("load_makespan_measured_steps", count(measured_makespan));
}

}  // namespace spsarl::run::detail
