// Termination signals → exit at once (nothing written yet) or one lock-free flag.
#include "spsarl/run/signals.hpp"

#include <unistd.h>

#include <atomic>
#include <csignal>

namespace spsarl::run {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
std::atomic<bool> g_deferred{false};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<int>::is_always_lock_free,
              "written from a signal handler");

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, SIGUSR2, SIGXCPU, SIGALRM};

extern "C" void on_stop_signal(int sig) {
  if (!g_deferred.load()) {
    // Only async-signal-safe calls here: write(2) and _exit(2).
    constexpr char kMessage[] = "spsarl: interrupted before anything was written\n";
    (void)!::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(130);
  }
  g_signal.store(sig);
  g_stop.store(true);
}

struct sigaction stop_action() noexcept {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a signal must not make a blocking write of the log fail (EINTR)
  return sa;
}

// SIGPIPE (the reader of stdout or stderr went away) is no interrupt: until a run writes files it
// is ignored, so the write fails with EPIPE and the command reports that its output could not
// be delivered (exit 1; `spsarl evaluate | true`, `spsarl --help | true`). A run writing files
// (`spsarl train ... | head`) then stops cleanly at its next iteration, as for SIGTERM.
void set_sigpipe(bool stop) noexcept {
  struct sigaction sa = stop_action();
  if (!stop) sa.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &sa, nullptr);
}

}  // namespace

void install_stop_handlers() noexcept {
  const struct sigaction sa = stop_action();
  for (const int sig : kStopSignals) ::sigaction(sig, &sa, nullptr);
  set_sigpipe(g_deferred.load());
  // SIGXFSZ (a write past `ulimit -f`) would kill the process mid-write (exit 153, no message,
  // a log cut short). Ignored, the write fails with EFBIG instead and takes the path of a full
  // disk: the log keeps its last flushed state, the error is reported, and --resume continues
  // once the limit is raised.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  ::sigaction(SIGXFSZ, &ignore, nullptr);
}

void defer_stop_signals() noexcept {
  g_deferred.store(true);
  set_sigpipe(true);
}

bool stop_requested() noexcept { return g_stop.load(); }

int stop_signal() noexcept { return g_signal.load(); }

void request_stop() noexcept { g_stop.store(true); }

}  // namespace spsarl::run
