// SIGINT/SIGTERM → one lock-free flag.
#include "spsarl/run/signals.hpp"

#include <atomic>
#include <csignal>

namespace spsarl::run {
namespace {

std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the flag is written from a signal handler");
extern "C" void on_stop_signal(int) { g_stop.store(true); }

}  // namespace

void install_stop_handlers() noexcept {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

bool stop_requested() noexcept { return g_stop.load(); }

void request_stop() noexcept { g_stop.store(true); }

}  // namespace spsarl::run
