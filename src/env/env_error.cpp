// EnvError messages and the once-per-process observation warnings (see env_error.hpp).
#include "spsarl/env/env_error.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdio>
#include <exception>
#include <sstream>

namespace spsarl::env {
namespace {

std::string context(std::string_view id, int step, std::uint64_t seed) {  // for EnvError
  return "environment '" + std::string(id) + "', " + episode_point(step) + " of the episode with reset seed " +
         std::to_string(seed);
}

void default_handler(std::string_view message) {
  std::fprintf(stderr, "spsarl: warning: %.*s\n", static_cast<int>(message.size()), message.data());
}

std::atomic<WarningHandler> g_handler{nullptr};
std::array<std::atomic<bool>, 1> g_warned{};  // one flag per EnvWarning

// Only the first caller per kind gets true, so one buffer per kind is never shared.
bool first_time(EnvWarning kind) { return !g_warned[static_cast<std::size_t>(kind)].exchange(true); }

void emit(std::string_view message) {
  const WarningHandler h = g_handler.load();
  (h != nullptr ? h : default_handler)(message);
}

}  // namespace

EnvError::EnvError(std::string_view id, int step, std::uint64_t seed, std::string_view what)
    : std::runtime_error(context(id, step, seed) + ": " + std::string(what)), id_(id), step_(step), seed_(seed) {}

std::string episode_point(int step) { return step == 0 ? std::string("reset") : "step " + std::to_string(step); }

void rethrow_as_env_error(const Env& env, int step, std::uint64_t seed) {
  try {
    throw;
  } catch (const EnvError&) {
    throw;
  } catch (const std::exception& e) {
    throw EnvError(env.id(), step, seed, std::string(step == 0 ? "reset" : "step") + " threw: " + e.what());
  } catch (...) {
    throw EnvError(env.id(), step, seed,
                   std::string(step == 0 ? "reset" : "step") + " threw an exception that is not a std::exception");
  }
}

WarningHandler set_warning_handler(WarningHandler handler) noexcept { return g_handler.exchange(handler); }

void reset_warnings() noexcept {
  for (auto& w : g_warned) w.store(false);
}

void ObservationCheck::report(std::span<const double> obs, int step, std::uint64_t seed) const {
  if (obs.size() != low_.size())
    throw EnvError(
        env_->id(), step, seed,
        "the observation has " + std::to_string(obs.size()) + " values, its space " + std::to_string(low_.size()));
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (!std::isfinite(obs[i]))
      throw EnvError(env_->id(), step, seed,
                     "observation component " + std::to_string(i) + " is " + round_trip_text(obs[i]) +
                         " (a bug in the environment, not a diverged policy)");
  }
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (obs[i] < low_[i] || obs[i] > high_[i]) {
      if (!first_time(EnvWarning::kObservationOutOfBounds)) return;
      // snprintf into a fixed buffer: the warning allocates nothing (the rollout's guarantee).
      static char buffer[1024];
      char where[32];
      if (step == 0)
        std::snprintf(where, sizeof where, "reset");
      else
        std::snprintf(where, sizeof where, "step %d", step);
      const std::string_view id = env_->id();
      const int n = std::snprintf(
          buffer, sizeof buffer,
          "environment '%.*s', %s of the episode with reset seed %llu: observation component %zu = %.17g is outside "
          "its declared bounds [%.17g, %.17g] (reported once; the run goes on unchanged, but the ESN input scaling "
          "assumes the bounds)",
          static_cast<int>(std::min<std::size_t>(id.size(), 200)), id.data(), where,
          static_cast<unsigned long long>(seed), i, obs[i], low_[i], high_[i]);
      emit(std::string_view(buffer, static_cast<std::size_t>(std::clamp(n, 0, static_cast<int>(sizeof buffer) - 1))));
      return;
    }
  }
}

std::string round_trip_text(double v) {
  std::ostringstream out;
  out.precision(17);
  out << v;
  return out.str();
}

}  // namespace spsarl::env
