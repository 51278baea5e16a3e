// A sweep's plan checked as a whole before any run starts: a bad config, variant or output path
// anywhere in the plan is reported once, and nothing is trained or written.
#include <fmt/format.h>

#include <set>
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
  for (const std::string& s : o.sets) {
    if (key_of(s) == "run.seed") p.add(fmt::format("--set {}: a sweep sets run.seed from --seeds; use --seeds", s));
    if (key_of(s) == "spsa.variant" && !o.variants.empty())
      p.add(fmt::format("--set {} and --variants both set spsa.variant: pass one of them", s));
  }
  std::error_code ec;
  if (std::filesystem::exists(o.out_dir, ec) && !std::filesystem::is_directory(o.out_dir, ec))
    p.add(fmt::format("--out-dir {} exists and is not a directory", o.out_dir.string()));
}

// Each config is loaded once per variant (the seed changes nothing a config check looks at but
// its range, which --seeds checked), with the names of the options the overrides came from.
void check_configs(const SweepOptions& o, const std::vector<SweepRun>& runs, Problems& p) {
  std::set<std::pair<std::filesystem::path, std::string>> done;
  for (const SweepRun& r : runs) {
    if (!done.emplace(r.config, r.variant).second) continue;
    const TrainOptions t = detail::train_options(o, r);
    std::vector<std::string> names;
    for (const auto& s : o.sets) names.push_back("--set " + s);
    if (t.variant) names.push_back("--variants " + *t.variant);
    names.push_back(fmt::format("--seeds {}", r.seed));
    try {
      config::load_config(r.config, config_overrides(t), names);
    } catch (const std::exception& e) {
      p.add(e.what());
    }
  }
}

}  // namespace

std::vector<std::string> check_sweep(const SweepOptions& o, const std::vector<SweepRun>& runs) {
  Problems p;
  check_sweep_options(o, p);
  check_configs(o, runs, p);
  for (const SweepRun& r : runs) {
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
