// spsarl._core.train: `spsarl train` (app::run_train) called from Python, serially or, under
// mpirun, on every rank, with the MPI session kept for the life of the process; and
// register_env, which puts a Python environment behind an id (python_env.hpp).
#include <fmt/format.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <array>
#include <csignal>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/train_command.hpp"
#include "bindings.hpp"
#include "python_env.hpp"
#include "spsarl/dist/mpi_session.hpp"
#include "spsarl/run/options.hpp"
#include "spsarl/run/signals.hpp"

namespace py = pybind11;

namespace spsarl::python {
namespace {

// MPI is initialised once per process (MPI_Init may not run twice) at the first train under
// mpirun, and finalised when the interpreter exits (atexit, registered by bind_train).
std::unique_ptr<dist::Session>& mpi_session() {
  static std::unique_ptr<dist::Session> session;
  return session;
}

// spsarl's stop handlers replace Python's during a run (Ctrl-C then stops the run cleanly,
// between iterations); Python's come back afterwards.
class SavedSignalHandlers {
 public:
  SavedSignalHandlers() {
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], nullptr, &saved_[i]);
  }
  ~SavedSignalHandlers() {
    for (std::size_t i = 0; i < kSignals.size(); ++i) sigaction(kSignals[i], &saved_[i], nullptr);
  }
  SavedSignalHandlers(const SavedSignalHandlers&) = delete;
  SavedSignalHandlers& operator=(const SavedSignalHandlers&) = delete;

 private:
  static constexpr std::array<int, 9> kSignals{SIGINT,  SIGTERM, SIGHUP,  SIGPIPE, SIGQUIT,
                                               SIGUSR1, SIGUSR2, SIGXCPU, SIGALRM};
  std::array<struct sigaction, 9> saved_{};
};

int train(run::TrainOptions options) {
  const SavedSignalHandlers saved;
  if (!dist::launched_under_mpi()) {
    run::install_stop_handlers();
    return app::run_train(options, nullptr);
  }
  if (!mpi_session()) {
    static int argc = 1;
    static char name[] = "python3";
    static char* args[] = {name, nullptr};
    static char** argv = args;
    mpi_session() = std::make_unique<dist::Session>(argc, argv);
  }
  run::install_stop_handlers();  // after MPI_Init, which may install handlers of its own
  dist::Communicator world = mpi_session()->world();
  return app::run_train(options, &world);
}

}  // namespace

void bind_train(py::module_& m) {
  m.def(
      "train",
      [](const std::filesystem::path& config, const std::filesystem::path& out, std::vector<std::string> sets,
         std::optional<std::string> variant, std::optional<std::uint64_t> seed, std::optional<std::string> method,
         std::string tag, bool overwrite, bool quiet, std::filesystem::path checkpoint, bool resume,
         std::filesystem::path resume_from, bool force, std::string command_line) {
        run::TrainOptions o;
        o.config = config, o.out = out, o.sets = std::move(sets), o.variant = std::move(variant), o.seed = seed;
        o.method = std::move(method), o.tag = std::move(tag), o.overwrite = overwrite, o.quiet = quiet;
        o.checkpoint = std::move(checkpoint), o.resume = resume, o.resume_from = std::move(resume_from);
        o.force = force, o.command_line = std::move(command_line);
        return train(std::move(o));
      },
      py::arg("config"), py::arg("out"), py::arg("sets") = std::vector<std::string>{}, py::arg("variant") = py::none(),
      py::arg("seed") = py::none(), py::arg("method") = py::none(), py::arg("tag") = "", py::arg("overwrite") = false,
      py::arg("quiet") = false, py::arg("checkpoint") = std::filesystem::path{}, py::arg("resume") = false,
      py::arg("resume_from") = std::filesystem::path{}, py::arg("force") = false, py::arg("command_line") = "");
  m.def(
      "register_env",
      [](std::string id, std::vector<double> observation_low, std::vector<double> observation_high,
         std::vector<int> position_indices, int num_actions, std::vector<double> action_low,
         std::vector<double> action_high, int max_episode_steps, py::object env) {
        env::EnvSpec spec{.id = std::move(id),
                          .params = {},  // a Python env takes its parameters in Python
                          .observation_low = std::move(observation_low),
                          .observation_high = std::move(observation_high),
                          .position_indices = std::move(position_indices),
                          .num_actions = num_actions,
                          .action_low = std::move(action_low),
                          .action_high = std::move(action_high),
                          .state_dim = 0,
                          .max_episode_steps = max_episode_steps,
                          .return_range = std::nullopt};  // a Python env declares none (yet)
        spec.state_dim = spec.observation_dim();          // PythonEnv::state() is the observation
        register_python_env(std::move(spec), std::move(env));
      },
      py::arg("id"), py::arg("observation_low"), py::arg("observation_high"), py::arg("position_indices"),
      py::arg("num_actions"), py::arg("action_low"), py::arg("action_high"), py::arg("max_episode_steps"),
      py::arg("env"));
  m.def("mpi_launched", &dist::launched_under_mpi);
  py::module_::import("atexit").attr("register")(py::cpp_function([] { mpi_session().reset(); }));
}

}  // namespace spsarl::python
