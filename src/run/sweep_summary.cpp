// The table a sweep ends with: each run's log read back (read only), in sweep order.
#include <cmath>
#include <limits>
#include <system_error>

#include "spsarl/run/sweep.hpp"
#include "spsarl/runlog/run_log.hpp"

namespace spsarl::run {
namespace {

constexpr std::size_t kScoreWindow = 100;  // the paper scores the last 100 iterations

SweepSummaryRow summarize(const SweepRun& r) {
  constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
  SweepSummaryRow row{r.name, "no log", 0, r.iterations, kNone, kNone};
  std::error_code ec;
  if (!std::filesystem::exists(r.out, ec)) return row;
  try {
    const io::RunContents log = io::read_run(r.out);
    row.status = log.status;
    row.iterations = static_cast<std::int64_t>(log.rows.size());
    if (!log.rows.empty()) row.final_eval = log.rows.back().eval_return;
    double sum = 0;
    std::size_t n = 0;
    for (std::size_t k = log.rows.size() > kScoreWindow ? log.rows.size() - kScoreWindow : 0; k < log.rows.size(); ++k)
      if (std::isfinite(log.rows[k].eval_return)) sum += log.rows[k].eval_return, ++n;
    if (n > 0) row.mean_last_100 = sum / static_cast<double>(n);
  } catch (const std::exception&) {
    row.status = "unreadable";
  }
  return row;
}

}  // namespace

std::vector<SweepSummaryRow> summarize_sweep(const std::vector<SweepRun>& runs) {
  std::vector<SweepSummaryRow> rows;
  rows.reserve(runs.size());
  for (const SweepRun& r : runs) rows.push_back(summarize(r));
  return rows;
}

}  // namespace spsarl::run
