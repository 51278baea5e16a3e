// `spsarl evaluate DIR`: the runs of a sweep directory grouped by task, method, variant and grid
// point, so that each setting's seeds are summarised together and no grid point is taken for
// another's repeat. The same rule as experiments/analysis/grid_points.py (its rules 1 and 3).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string_view>

#include "evaluate_internal.hpp"
#include "json.hpp"
#include "spsarl/optim/spsa.hpp"
#include "spsarl/run/sweep.hpp"

namespace spsarl::run::detail {
namespace {

using Point = std::vector<std::pair<std::string, std::string>>;

// Keys whose differences never make two runs different settings.
constexpr std::string_view kIgnoredKeys[] = {
    "run.seed",        "run.name",        "run.method",           "spsa.variant",
    "run.iterations",  "run.flush_every", "run.checkpoint_every", "run.hash_check_every",
    "run.mpi_schedule", "run.rank_timeout_s"};

bool ignored(const std::string& key) {
  return std::find(std::begin(kIgnoredKeys), std::end(kIgnoredKeys), key) != std::end(kIgnoredKeys);
}

// {log file name: grid point} of DIR/manifest.json; empty without a readable manifest (then the
// configs alone give the points).
std::map<std::string, Point> manifest_points(const std::filesystem::path& dir) {
  std::ifstream in(dir / "manifest.json", std::ios::binary);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  std::map<std::string, Point> out;
  try {
    const json::Value v = json::parse(text.str());
    if (!v.is_object() || !v.contains("runs") || !v.at("runs").is_array()) return {};
    for (const json::Value& e : v.at("runs")) {
      if (!e.is_object() || !e.contains("log") || !e.contains("grid") || !e.at("log").is_string() ||
          !e.at("grid").is_object())
        continue;
      Point p;
      for (const auto& [key, value] : e.at("grid").items())
        p.emplace_back(key, value.is_string() ? value.get<std::string>() : value.is_number() ? value.dump() : "");
      out[e.at("log").get<std::string>()] = std::move(p);
    }
  } catch (const std::exception&) {
    return {};
  }
  return out;
}

// The manifest lists a point's keys sorted; the run name has them in --grid order.
void in_name_order(Point& p, const std::string& run_name) {
  const auto at = [&](const std::pair<std::string, std::string>& kv) {
    return run_name.find(encode_grid_item(kv.first, kv.second));
  };
  std::stable_sort(p.begin(), p.end(), [&](const auto& a, const auto& b) { return at(a) < at(b); });
}

std::string kind_of(const EvaluationPlan& p) {
  return p.config.run.method == config::Method::kSpsa ? std::string(optim::to_string(p.config.spsa.variant))
                                                      : std::string(config::to_string(p.config.run.method));
}

std::string label_of(const std::string& kind, const Point& point) {
  std::string out = kind;
  for (const auto& [key, value] : point) {
    const std::string brief = key.substr(key.rfind('.') + 1);
    const bool unique = std::count_if(point.begin(), point.end(), [&](const auto& kv) {
                          return kv.first.substr(kv.first.rfind('.') + 1) == brief;
                        }) == 1;
    out += " " + (unique ? brief : key) + "=" + value;
  }
  return out;
}

}  // namespace

std::vector<EvaluationGroup> group_plans(const std::filesystem::path& dir, const std::vector<EvaluationPlan>& plans) {
  const std::map<std::string, Point> listed = manifest_points(dir);
  std::vector<Point> points(plans.size());
  std::vector<std::map<std::string, std::string>> configs(plans.size());
  std::map<std::string, std::vector<std::size_t>> series;  // task, method and variant -> plans
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const EvaluationPlan& p = plans[i];
    for (const auto& [key, value] : p.config.resolved()) configs[i][key] = value;
    if (const auto it = listed.find(p.path.filename().string()); it != listed.end()) {
      points[i] = it->second;
      in_name_order(points[i], p.run.run);
    }
    series[p.config.run.name + '\n' + kind_of(p)].push_back(i);
  }
  // Every key whose value differs within a series joins the point of each of its runs.
  for (const auto& [name, members] : series) {
    std::set<std::string> differing;
    for (const auto& [key, value] : configs[members.front()])
      for (const std::size_t i : members)
        if (!ignored(key) && configs[i].count(key) && configs[i].at(key) != value) differing.insert(key);
    for (const std::size_t i : members)
      for (const std::string& key : differing)
        if (std::none_of(points[i].begin(), points[i].end(), [&](const auto& kv) { return kv.first == key; }))
          points[i].emplace_back(key, configs[i].at(key));
  }
  // Runs are of one group when their points have the same keys with the same values in force.
  std::vector<EvaluationGroup> groups;
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const EvaluationPlan& p = plans[i];
    std::string key = p.config.run.name + '\n' + kind_of(p);
    for (const auto& [k, v] : points[i]) key += '\n' + k + '=' + (configs[i].count(k) ? configs[i].at(k) : v);
    auto [it, added] = index.emplace(key, groups.size());
    if (added) {
      const bool spsa = p.config.run.method == config::Method::kSpsa;
      groups.push_back(EvaluationGroup{.task = p.config.run.name,
                                       .method = std::string(config::to_string(p.config.run.method)),
                                       .variant = spsa ? kind_of(p) : "",
                                       .grid = points[i],
                                       .label = label_of(kind_of(p), points[i]),
                                       .runs = {}});
    }
    groups[it->second].runs.push_back(i);
  }
  return groups;
}

void summarise_groups(std::vector<EvaluationGroup>& groups, const std::vector<io::EvaluatedRun>& runs) {
  for (EvaluationGroup& g : groups) {
    const double n = static_cast<double>(g.runs.size());
    double sum = 0.0;
    g.min = g.max = runs[g.runs.front()].stats.mean;
    for (const std::size_t i : g.runs) {
      const double m = runs[i].stats.mean;
      sum += m;
      // A NaN mean (a run whose returns are NaN) makes every figure of its group NaN, never hidden.
      if (std::isnan(m) || std::isnan(g.min)) {
        g.min = g.max = std::nan("");
      } else {
        g.min = std::min(g.min, m), g.max = std::max(g.max, m);
      }
    }
    g.mean = sum / n;
    double squares = 0.0;
    for (const std::size_t i : g.runs) squares += (runs[i].stats.mean - g.mean) * (runs[i].stats.mean - g.mean);
    g.std = g.runs.size() > 1 ? std::sqrt(squares / (n - 1.0)) : 0.0;
  }
}

}  // namespace spsarl::run::detail
