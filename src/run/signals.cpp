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

constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGQUIT, SIGUSR1, SIGUSR2, SIGXCPU, SIGALRM};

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

}  // namespace

void install_stop_handlers() noexcept {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // a signal must not make a blocking write of the log fail (EINTR)
  for (const int sig : kStopSignals) ::sigaction(sig, &sa, nullptr);
}

void defer_stop_signals() noexcept { g_deferred.store(true); }

bool stop_requested() noexcept { return g_stop.load(); }

int stop_signal() noexcept { return g_signal.load(); }

void request_stop() noexcept { g_stop.store(true); }

}  // namespace spsarl::run
