// `spsarl evaluate`: the table and the JSON object. Doubles are printed in their shortest
// round-trip form (fmt's "{}"), so the JSON reproduces every bit; NaN and ±inf, which JSON
// cannot hold, are printed as null.
#include "app/evaluate_command.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>

#include "app/console.hpp"
#include "spsarl/dist/mpi_session.hpp"
#include "spsarl/run/options.hpp"

namespace spsarl::app {
namespace {

std::string number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : "null"; }

std::string text(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\')
      out += fmt::format("\\{}", ch);
    else if (c < 0x20)
      out += fmt::format("\\u{:04x}", static_cast<unsigned>(c));
    else
      out += ch;
  }
  return out + "\"";
}

template <class T, class F>
std::string list(const std::vector<T>& v, F each) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) out += ',';
    out += each(v[i]);
  }
  return out + "]";
}

// With --theta best: which θ_best was evaluated, as `,"best":{...}`; otherwise nothing.
std::string best_field(const io::EvaluatedRun& r) {
  if (!r.best) return "";
  const io::BestChoice& b = *r.best;
  return fmt::format(
      ",\"best\":{{\"iteration\":{},\"eval_return\":{},\"first_iteration\":{},\"next_iteration\":{}"
      "}}",
      b.iteration, number(b.eval_return), b.first_iteration, b.next_iteration);
}

// One run's fields (without the braces), shared by the single-run and the sweep object.
std::string run_fields(const io::EvaluatedRun& r) {
  const ReturnStats& s = r.stats;
  const std::string fields = fmt::format(
      "\"log\":{},\"run\":{},\"method\":{},\"head\":{},\"env\":{},\"training_status\":{},\"theta_"
      "iteration\":{},"
      "\"max_episode_steps\":{},\"episodes\":{},\"steps\":{},\"mean\":{},\"std\":{},\"min\":{},"
      "\"max\":{},\"iqm\":{},"
      "\"mean_length\":{},\"returns\":{},\"lengths\":{}",
      text(r.log), text(r.run), text(r.method), text(r.head), text(r.env_id), text(r.training_status),
      r.theta_iteration, r.max_episode_steps, s.episodes, s.steps, number(s.mean), number(s.std), number(s.min),
      number(s.max), number(s.iqm), number(s.mean_length), list(r.returns, number),
      list(r.lengths, [](std::int64_t n) { return std::to_string(n); }));
  return fields + best_field(r);
}

// A directory's groups (run::EvaluationGroup): each setting's runs and the statistics over them.
std::string group_fields(const run::EvaluationGroup& g, const std::vector<io::EvaluatedRun>& runs) {
  std::string grid = "{";
  for (std::size_t i = 0; i < g.grid.size(); ++i)
    grid += fmt::format("{}{}:{}", i > 0 ? "," : "", text(g.grid[i].first), text(g.grid[i].second));
  grid += "}";
  return fmt::format(
      "{{\"task\":{},\"method\":{},\"variant\":{},\"grid\":{},\"label\":{},\"runs\":{},\"n\":{},\"mean\":{},"
      "\"std\":{},\"min\":{},\"max\":{}}}",
      text(g.task), text(g.method), text(g.variant), grid, text(g.label),
      list(g.runs, [&](std::size_t i) { return text(runs[i].run); }), g.runs.size(), number(g.mean), number(g.std),
      number(g.min), number(g.max));
}

std::string json(const run::EvaluationResult& res) {
  const io::EvaluationInfo& i = res.info;
  const std::string common = fmt::format("\"theta\":{},\"mode\":{},\"seed\":{},\"sets\":{}", text(i.theta),
                                         text(i.mode), i.seed, list(i.sets, text));
  if (!res.directory) return fmt::format("{{{},{}}}\n", run_fields(res.runs.front()), common);
  return fmt::format("{{\"log\":{},\"episodes\":{},{},\"runs\":{},\"groups\":{}}}\n", text(i.source), i.episodes,
                     common,
                     list(res.runs, [](const io::EvaluatedRun& r) { return fmt::format("{{{}}}", run_fields(r)); }),
                     list(res.groups, [&](const run::EvaluationGroup& g) { return group_fields(g, res.runs); }));
}

std::string table(const run::EvaluationResult& res, const std::filesystem::path& out) {
  const io::EvaluationInfo& i = res.info;
  std::string sets;
  for (const std::string& s : i.sets) sets += ", --set " + s;
  std::string t = fmt::format("spsarl evaluate: {} episodes per run, θ {}, mode {}, seed {}{}\n", i.episodes, i.theta,
                              i.mode, i.seed, sets);
  t += fmt::format("{:<40} {:>12} {:>10} {:>12} {:>12} {:>12} {:>10}\n", "run", "mean", "sd", "min", "max", "IQM",
                   "mean len");
  for (const io::EvaluatedRun& r : res.runs) {
    const ReturnStats& s = r.stats;
    t += fmt::format("{:<40} {:>12.4f} {:>10.4f} {:>12.4f} {:>12.4f} {:>12.4f} {:>10.2f}\n", r.run, s.mean, s.std,
                     s.min, s.max, s.iqm, s.mean_length);
  }
  if (!res.groups.empty()) {
    t += fmt::format(
        "groups (runs of one variant or method and grid point): mean, sd, min and max of the runs' means\n");
    t += fmt::format("{:<24} {:<40} {:>4} {:>12} {:>10} {:>12} {:>12}\n", "task", "group", "runs", "mean", "sd", "min",
                     "max");
    for (const run::EvaluationGroup& g : res.groups)
      t += fmt::format("{:<24} {:<40} {:>4} {:>12.4f} {:>10.4f} {:>12.4f} {:>12.4f}\n", g.task, g.label, g.runs.size(),
                       g.mean, g.std, g.min, g.max);
  }
  for (const io::EvaluatedRun& r : res.runs)
    if (r.best)
      t += fmt::format("{}: θ_best = θ_{} (eval_return {} at iteration {}, best of iterations {} .. {})\n", r.run,
                       r.theta_iteration, r.best->eval_return, r.best->iteration, r.best->first_iteration,
                       r.best->next_iteration - 1);
  if (!out.empty()) t += fmt::format("spsarl evaluate: wrote {}\n", out.string());
  return t;
}

}  // namespace

int run_evaluate(const run::EvaluateOptions& options, bool as_json, dist::Communicator* comm) {
  const bool root = comm == nullptr || comm->rank() == 0;
  run::EvaluationResult res;
  try {
    res = run::evaluate(options, comm);
  } catch (const std::exception& e) {
    if (root) console::err("spsarl evaluate: error: {}\n", e.what());
    return run::kExitError;
  }
  // The printed table or JSON object is the result: if stdout cannot take it (closed or full),
  // fail rather than exit 0 with nothing delivered. Rank 0 prints; every rank exits with its code.
  const auto print = [&]() -> int {
    std::string result;
    try {
      result = as_json ? json(res) : table(res, options.out);
    } catch (const std::exception& e) {  // formatting fails only for lack of memory
      console::err("spsarl evaluate: error: {}\n", e.what());
      return run::kExitError;
    }
    if (!console::write_result(stdout, result)) {
      // Say whether --out holds the result: a broken pipe is not an interrupt (exit 1, not 130).
      console::err("spsarl evaluate: error: could not write the {} to stdout{}{}\n",
                   as_json ? "JSON result" : "result table", console::undelivered_reason(),
                   options.out.empty() ? "; no --out file was written"
                                       : fmt::format(" (the evaluation file {} is written)", options.out.string()));
      return run::kExitError;
    }
    return run::kExitOk;
  };
  std::int32_t code = root ? print() : run::kExitOk;
  if (comm != nullptr) comm->broadcast(&code, sizeof code, 0);
  return code;
}

}  // namespace spsarl::app
