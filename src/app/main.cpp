// The `spsarl` command line: parses arguments (CLI11) and dispatches to src/app/commands.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <iostream>

#include "spsarl/app/gym_check.hpp"
#include "spsarl/app/train_command.hpp"
#include "spsarl/dist/mpi_session.hpp"
#include "spsarl/run/signals.hpp"
#include "spsarl/version.hpp"

int main(int argc, char** argv) {
  CLI::App app{"spsarl: SPSA training of echo-state-network policies (Ramamurthy et al., 2018)"};
  app.set_version_flag("--version", spsarl::kVersion);
  app.require_subcommand(1);

  spsarl::run::TrainOptions train;
  CLI::App* t = app.add_subcommand("train", "Train a policy and log the run to HDF5");
  t->add_option("--config", train.config, "TOML config (see experiments/configs); with --resume, default: the checkpoint's");
  t->add_option("--set", train.sets, "Override a config value: section.key=value (repeatable)");
  t->add_option("--variant", train.variant, "SPSA variant: output, all or alternating");
  t->add_option("--seed", train.seed, "Run seed");
  t->add_option("--method", train.method, "spsa (default), q, sarsa or actor_critic");
  t->add_option("--out", train.out, "HDF5 run log to write")->required();
  t->add_flag("--overwrite", train.overwrite, "Replace an existing output file");
  t->add_flag("--quiet", train.quiet, "No progress line");
  t->add_option("--checkpoint", train.checkpoint, "Checkpoint file to write (default: OUT.ckpt beside --out)");
  CLI::Option* resume =
      t->add_option("--resume", train.resume_from,
                    "Continue the run of --out from a checkpoint (default: the --checkpoint one)")
          ->expected(0, 1);
  t->add_flag("--force", train.force, "With --resume: accept a config that differs from the checkpoint's");

  spsarl::run::SweepOptions sweep;
  CLI::App* s = app.add_subcommand("sweep", "Train many runs (configs x variants x seeds), in parallel under MPI");
  s->add_option("--config", sweep.configs, "TOML config (repeatable)")->required();
  s->add_option("--variants", sweep.variants, "SPSA variants, comma separated (default: the config's)")->delimiter(',');
  s->add_option("--seeds", sweep.seeds, "Seeds: 0-9 or 0,3,5 (default 0)");
  s->add_option("--set", sweep.sets, "Override a config value in every run: section.key=value");
  s->add_option("--out-dir", sweep.out_dir, "Directory for one HDF5 log per run")->required();
  s->add_option("--group-size", sweep.group_size, "Ranks per run under MPI (default 1)");
  s->add_flag("--overwrite", sweep.overwrite, "Replace existing logs");
  s->add_flag("--resume", sweep.resume, "Continue interrupted runs from their checkpoints");
  s->add_flag("--quiet", sweep.quiet, "No per-run lines");

  std::string gym_dir;
  CLI::App* g = app.add_subcommand("gym-check", "Replay Gymnasium reference trajectories and compare");
  g->add_option("DIR", gym_dir, "Directory of trajectory CSVs")->required();

  // CLI11_PARSE would exit with CLI11's own codes (104, 106, 109, ...); the documented code for
  // any command-line syntax error is kExitUsage. --help and --version still exit 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : spsarl::run::kExitUsage;
  }

  // SIGINT/SIGTERM from here on stop a run cleanly between iterations (status `interrupted`).
  spsarl::run::install_stop_handlers();
  if (t->parsed()) {
    train.resume = resume->count() > 0;
    // Under mpirun/srun every rank runs the same trainer; without it, no MPI is initialised.
    if (spsarl::dist::launched_under_mpi()) {
      spsarl::dist::Session session(argc, argv);
      spsarl::dist::Communicator world = session.world();
      return spsarl::app::run_train(train, &world);
    }
    const int rc = spsarl::app::run_train(train);
    // HDF5 1.10 crashes in its atexit handler (H5F__close_cb) when a file's close failed earlier,
    // e.g. on a full disk, turning exit code 1 into a SIGSEGV. Every RunLog is closed by now, so
    // an error exit may skip the library's exit handlers. (Workaround until RunLog handles it.)
    if (rc != spsarl::run::kExitOk) {
      std::fflush(nullptr);
      std::_Exit(rc);
    }
    return rc;
  }
  if (s->parsed()) {
    if (spsarl::dist::launched_under_mpi()) {
      spsarl::dist::Session session(argc, argv);
      spsarl::dist::Communicator world = session.world();
      return spsarl::app::run_sweep(sweep, &world);
    }
    return spsarl::app::run_sweep(sweep, nullptr);
  }
  if (g->parsed()) return spsarl::app::run_gym_check(gym_dir, std::cout, std::cerr);
  return 1;
}
