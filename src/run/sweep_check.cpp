// A sweep's plan checked as a whole before any run starts: a bad config, variant or output path
// anywhere in the plan is reported once, and nothing is trained or written.
#include <fmt/format.h>

#include <map>
#include <optional>
#include <set>
#include <tuple>
#include <stdexcept>

#include "run_setup.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/run/sweep.hpp"
#include "sweep_internal.hpp"

namespace spsarl::run {
namespace {

// Collects messages in order, each once, so a config error shared by many runs appears once.
class Problems {
 public:
  void add(const std::string& m) {
    if (seen_.insert(m).second) list_.push_back(m);
  }
  [[nodiscard]] std::vector<std::string> take() { return std::move(list_); }

 private:
  std::set<std::string> seen_;
  std::vector<std::string> list_;
};

std::string key_of(const std::string& assignment) { return assignment.substr(0, assignment.find('=')); }

void check_sweep_options(const SweepOptions& o, Problems& p) {
  if (o.group_size < 1) p.add(fmt::format("--group-size {}: must be at least 1", o.group_size));
  if (o.resume && o.overwrite)
    p.add("--resume and --overwrite contradict each other: --resume continues the logs in --out-dir, --overwrite "
          "replaces them; pass one of them");
  if (o.extend && o.overwrite)
    p.add(
        "--extend and --overwrite contradict each other: --extend adds runs to the sweep in --out-dir and keeps its "
        "logs, --overwrite replaces them; pass one of them");
  for (const std::string& s : o.sets) {
    if (key_of(s) == "run.seed") p.add(fmt::format("--set {}: a sweep sets run.seed from --seeds; use --seeds", s));
    if (key_of(s) == "spsa.variant" && !o.variants.empty())
      p.add(fmt::format("--set {} and --variants both set spsa.variant: pass one of them", s));
  }
  std::error_code ec;
  if (std::filesystem::exists(o.out_dir, ec) && !std::filesystem::is_directory(o.out_dir, ec))
    p.add(fmt::format("--out-dir {} exists and is not a directory", o.out_dir.string()));
}

std::string describe(const GridPoint& point) {
  std::string out;
  for (const auto& [key, value] : point) out += fmt::format("{}{}={}", out.empty() ? "" : " ", key, value);
  return out;
}

// The config of run `r` with its overrides, named by the options they came from (throws).
config::Config load_run_config(const SweepOptions& o, const SweepRun& r) {
  const TrainOptions t = detail::train_options(o, r);
  std::vector<std::string> names;
  for (const auto& s : o.sets) names.push_back("--set " + s);
  for (const auto& [key, value] : r.grid) names.push_back(fmt::format("--grid {}={}", key, value));
  if (t.variant) names.push_back("--variants " + *t.variant);
  names.push_back(fmt::format("--seeds {}", r.seed));
  return config::load_config(r.config, config_overrides(t), names);
}

// Each grid value is first tried alone with the config and variant, so a bad value is reported
// once, not once for every grid point it is part of, and an unknown key once, not once a value.
// True: a value of `r` is bad.
class GridValueCheck {
 public:
  GridValueCheck() {
    for (const config::KeyDoc& k : config::key_reference()) known_.insert(k.key);
  }

  bool bad(const SweepOptions& o, const SweepRun& r, Problems& p) {
    bool any = false;
    for (const auto& item : r.grid) {
      const bool known = known_.count(item.first) != 0;
      const std::string id = fmt::format("{}\n{}\n{}={}", r.config.string(), r.variant, item.first,
                                         known ? item.second : std::string());
      auto [it, fresh] = verdict_.emplace(id, false);
      if (fresh) {
        SweepRun alone = r;
        alone.grid = {item};
        try {
          (void)load_run_config(o, alone);
        } catch (const std::exception& e) {
          p.add(e.what());
          it->second = true;
        }
      }
      any = any || it->second;
    }
    return any;
  }

 private:
  std::set<std::string> known_;          ///< every config key, "section.key"
  std::map<std::string, bool> verdict_;  ///< id -> the value is bad
};

// Each config is loaded once per variant and grid point (the seed changes nothing a config check
// looks at but its range, which --seeds checked), with the names of the options the overrides
// came from. Each run of that group then gets its name and hash from a copy with its seed.
void check_configs(const SweepOptions& o, std::vector<SweepRun>& runs, Problems& p) {
  std::map<std::tuple<std::filesystem::path, std::string, std::string>, const GridPoint*> same_config;
  GridValueCheck values;
  std::optional<config::Config> loaded;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    SweepRun& r = runs[i];
    const bool first_of_group = i == 0 || runs[i - 1].config != r.config || runs[i - 1].variant != r.variant ||
                                runs[i - 1].grid != r.grid;
    if (first_of_group) {
      loaded.reset();
      if (values.bad(o, r, p)) continue;
      try {
        loaded = load_run_config(o, r);
      } catch (const std::exception& e) {
        p.add(e.what());
      }
      // Two values that read the same (1e-3 and 0.001) would be one run under two names.
      if (loaded && !r.grid.empty()) {
        const auto [it, fresh] = same_config.emplace(std::tuple(r.config, r.variant, loaded->hash()), &r.grid);
        if (!fresh)
          p.add(fmt::format("--grid: {} and {} give the same config ({}); list each value once", describe(*it->second),
                            describe(r.grid), r.config.string()));
      }
    }
    if (!loaded) continue;
    loaded->run.seed = r.seed;
    r.name = detail::run_name(*loaded, grid_tag(r.grid));
    r.config_hash = loaded->hash();
    r.out = o.out_dir / (r.name + ".h5");
    r.iterations = loaded->run.iterations;
  }
}

// The log's file name is the run name, so two runs of one name would share a log.
void check_names(const std::vector<SweepRun>& runs, Problems& p) {
  std::map<std::string, const SweepRun*> by_name;
  for (const SweepRun& r : runs) {
    if (r.name.empty()) continue;
    const auto [it, fresh] = by_name.emplace(r.name, &r);
    if (!fresh)
      p.add(fmt::format("sweep: {} and {} would both write {} (both are the run {}); give one of them another "
                        "run.name",
                        it->second->config.string(), r.config.string(), r.out.string(), r.name));
  }
}

}  // namespace

std::vector<std::string> check_sweep(const SweepOptions& o, std::vector<SweepRun>& runs) {
  Problems p;
  check_sweep_options(o, p);
  check_configs(o, runs, p);
  check_names(runs, p);
  for (const SweepRun& r : runs) {
    if (r.out.empty()) continue;
    try {
      detail::check_output_path_lengths(r.out, io::checkpoint_sibling(r.out, ".ckpt"), "log");
    } catch (const std::exception& e) {
      p.add(e.what());
      break;  // one is enough: every run's name is built the same way
    }
  }
  return p.take();
}

}  // namespace spsarl::run
