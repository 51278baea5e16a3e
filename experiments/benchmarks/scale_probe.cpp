// scale_probe: the costs of one run configuration at one reservoir size, for scale.sh.
//
// Serial, in one process (so peak RSS is this configuration's): init (θ_0 with the spectral
// radius, the ESN, SPSA), one ESN step, and a few SPSA iterations of the trainer's own pieces,
// timed separately: δ generation + θ± forming (Spsa::perturbed), rollouts (set θ + episode),
// the update (Spsa::tell), logging (an HDF5 row, flushed) and the θ hash; then one checkpoint
// of θ (size and time). Prints one JSON object.
// usage: scale_probe CONFIG ITERATIONS OUT_DIR [--set key=value]...
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <string>
#include <vector>

#include "spsarl/checkpoint/checkpoint.hpp"
#include "spsarl/config/config.hpp"
#include "spsarl/runlog/run_log.hpp"
#include "spsarl/train/episode_runner.hpp"
#include "spsarl/train/memory_estimate.hpp"
#include "spsarl/train/task_setup.hpp"
#include "spsarl/train/trainer.hpp"

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

double peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) * 1024.0;
}

// Median seconds of one ESN step (θ_0 loaded, random inputs), over enough steps for ~0.3 s.
double esn_step_seconds(spsarl::policy::Policy& policy, const Eigen::VectorXd& theta) {
  spsarl::policy::Esn& esn = policy.esn();
  esn.set_theta({theta.data(), static_cast<std::size_t>(theta.size())});
  esn.reset();
  spsarl::rng::Stream in(spsarl::rng::Key{.run_seed = 1});
  std::vector<double> s(static_cast<std::size_t>(esn.config().n_inputs));
  std::vector<double> samples;
  const auto t_all = Clock::now();
  while (since(t_all) < 0.3 || samples.size() < 5) {
    for (double& x : s) x = in.uniform(-1.0, 1.0);
    const auto t0 = Clock::now();
    for (int i = 0; i < 10; ++i) (void)esn.step(s);
    samples.push_back(since(t0) / 10);
  }
  return median(samples);
}

// The trainer's pieces of `iterations` SPSA iterations, each timed on its own (medians).
struct IterationTimes {
  double delta = 0, rollout = 0, update = 0, log = 0, hash = 0, steps = 0;
};

// What every rank builds: the ESN task (θ_0, with the spectral radius), its policy and SPSA.
struct Probe {
  spsarl::train::TaskSetup task;
  spsarl::policy::Policy policy;
  spsarl::optim::Spsa spsa;
  explicit Probe(const spsarl::config::Config& cfg)
      : task(spsarl::train::make_task_setup(cfg)),
        policy(task.policy, task.head),
        spsa(spsarl::train::spsa_options(cfg), task.layout, task.theta_initial) {}
};

IterationTimes time_iterations(const spsarl::config::Config& cfg, Probe& runner, Eigen::VectorXd& theta,
                               spsarl::io::RunLog& log, int iterations) {
  using namespace spsarl;
  const optim::Spsa& spsa = runner.spsa;
  const int n_dirs = cfg.spsa.directions;
  Eigen::VectorXd scratch(theta.size());
  std::vector<double> t_delta, t_roll, t_update, t_log, t_hash, fp(static_cast<std::size_t>(n_dirs)),
      fm(static_cast<std::size_t>(n_dirs));
  std::int64_t steps = 0;
  for (int k = 0; k < iterations; ++k) {
    const optim::Ask ask = spsa.ask(k);
    double d = 0, roll = 0;
    for (int j = 0; j < n_dirs; ++j) {
      for (int sign : {+1, -1}) {
        auto t = Clock::now();
        spsa.perturbed(ask, j, sign, theta, scratch);
        d += since(t);
        t = Clock::now();
        const train::WorkItem item{
            .iteration = k, .direction = j, .sign = sign > 0 ? train::Sign::kPlus : train::Sign::kMinus};
        const std::uint64_t env_seed =
            rng::derive_seed(train::episode_key(cfg.run.seed, item, true, rng::Purpose::kEnvReset));
        rng::Stream actions(train::episode_key(cfg.run.seed, item, true, rng::Purpose::kAction));
        const policy::EpisodeResult r =
            policy::run_episode(*runner.task.env, *runner.task.filter, runner.policy,
                                {scratch.data(), static_cast<std::size_t>(scratch.size())}, env_seed, actions);
        roll += since(t);
        steps += r.steps;
        (sign > 0 ? fp : fm)[static_cast<std::size_t>(j)] = r.total_reward;
      }
    }
    t_delta.push_back(d);
    t_roll.push_back(roll);
    auto t = Clock::now();
    (void)spsa.tell(ask, fp, fm, theta);
    t_update.push_back(since(t));
    t = Clock::now();
    log.append(IterationStats{.iteration = k, .f_plus = fp[0], .f_minus = fm[0]});
    log.flush();
    t_log.push_back(since(t));
    t = Clock::now();
    volatile std::uint64_t h = train::theta_hash(theta);
    (void)h;
    t_hash.push_back(since(t));
  }
  return {median(t_delta), median(t_roll), median(t_update),
          median(t_log),   median(t_hash), static_cast<double>(steps) / iterations};
}

double cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

}  // namespace

int main(int argc, char** argv) try {
  using namespace spsarl;
  if (argc < 4) {
    std::fprintf(stderr, "usage: scale_probe CONFIG ITERATIONS OUT_DIR [--set key=value]...\n");
    return 2;
  }
  std::vector<std::string> sets;
  for (int i = 4; i + 1 < argc; i += 2) sets.emplace_back(argv[i + 1]);
  const config::Config cfg = config::load_config(argv[1], sets);
  const int iterations = std::stoi(argv[2]);
  const std::filesystem::path out_dir = argv[3];
  std::filesystem::create_directories(out_dir);

  // Wall and CPU time: on a shared machine the wall time also counts the time slices other
  // processes took; the CPU time does not.
  auto t0 = Clock::now();
  const double cpu0 = cpu_seconds();
  Probe runner(cfg);
  const double init_s = since(t0);
  const double init_cpu_s = cpu_seconds() - cpu0;
  Eigen::VectorXd theta = runner.task.theta_initial;
  const double step_s = esn_step_seconds(runner.policy, theta);
  const bool sparse_kernel = runner.policy.esn().sparse_enabled();

  io::RunInfo info;
  info.name = "scale";
  info.config_hash = cfg.hash();
  info.seed = cfg.run.seed;
  info.method = "spsa";
  info.variant = optim::to_string(cfg.spsa.variant);
  info.resolved = cfg.resolved();
  info.layout = runner.task.layout;
  info.theta_initial = theta;
  std::filesystem::remove(out_dir / "scale.h5");
  io::RunLog log = io::RunLog::open(out_dir / "scale.h5", info, io::OpenMode::kCreate);

  const IterationTimes it = time_iterations(cfg, runner, theta, log, iterations);
  log.close();

  io::Checkpoint c;
  c.name = "scale";
  c.state["theta"] = theta;
  c.theta_hash = train::theta_hash(theta);
  const std::filesystem::path ckpt = out_dir / "scale.ckpt";
  t0 = Clock::now();
  io::save_checkpoint(ckpt, c);
  const double ckpt_s = since(t0);
  const auto ckpt_bytes = static_cast<double>(std::filesystem::file_size(ckpt));
  t0 = Clock::now();
  (void)io::load_checkpoint(ckpt);
  const double ckpt_load_s = since(t0);

  std::printf(
      "{\"n\": %d, \"connectivity\": %.6g, \"dim\": %lld, \"sparse_kernel\": %s, \"init_s\": %.6g, \"init_cpu_s\": "
      "%.6g, "
      "\"esn_step_s\": %.6g, \"rollout_s\": %.6g, \"delta_s\": %.6g, \"update_s\": %.6g, \"log_s\": %.6g, "
      "\"hash_s\": %.6g, \"steps_per_iteration\": %.6g, \"checkpoint_bytes\": %.0f, \"checkpoint_s\": %.6g, "
      "\"checkpoint_load_s\": %.6g, \"peak_rss_bytes\": %.0f, \"estimate_bytes\": %.0f}\n",
      cfg.policy.reservoir_size, cfg.policy.reservoir_connectivity, static_cast<long long>(theta.size()),
      sparse_kernel ? "true" : "false", init_s, init_cpu_s, step_s, it.rollout, it.delta, it.update, it.log, it.hash,
      it.steps, ckpt_bytes, ckpt_s, ckpt_load_s, peak_rss_bytes(),
      static_cast<double>(train::estimate_memory(cfg).total()));
  std::filesystem::remove_all(out_dir);
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "scale_probe: %s\n", e.what());
  return 1;
}
