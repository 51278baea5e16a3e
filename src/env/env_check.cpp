// check-env (see env_check.hpp): random-action episodes through the Env interface, every
// observation, reward and flag checked, and the same episodes replayed for bit-identity.
#include "spsarl/env/env_check.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <sstream>

#include "spsarl/core/exception_text.hpp"
#include "spsarl/env/env_error.hpp"
#include "spsarl/env/registry.hpp"
#include "spsarl/env/spec.hpp"
#include "spsarl/rng/keyed.hpp"

namespace spsarl::env {
namespace {

using Status = EnvCheckItem::Status;

std::string at(int step, std::uint64_t seed) {
  return episode_point(step) + " of the episode with reset seed " + std::to_string(seed);
}

// The problem kinds, in report order; the first problem of each kind is kept.
enum Kind { kReset, kObservations, kStep, kTimeLimit, kAfterEnd, kDeterminism, kSeeds, kKinds };
constexpr std::array<const char*, kKinds> kNames = {"reset",         "observations", "step", "time limit",
                                                    "after the end", "determinism",  "seeds"};

// One episode as bits: per step the observation, the state, the reward and the flags.
struct Episode {
  std::vector<std::uint64_t> bits;
  int steps = 0;
  bool complete = false;  // reached terminated or truncated without an error
};

class Checker {
 public:
  void note(Kind k, std::string what) {
    if (!first_[k]) first_[k] = std::move(what);
  }
  [[nodiscard]] const std::optional<std::string>& first(Kind k) const { return first_[k]; }

  // reset(seed), then steps until the episode ends.
  Episode play(Env& e, std::uint64_t seed, bool probe_after_end) {
    Episode ep;
    rng::Stream actions(seed, rng::Purpose::kAction);
    if (!reset(e, seed, ep)) return ep;
    play_on(e, actions, seed, ep, 0, probe_after_end);
    return ep;
  }

  bool reset(Env& e, std::uint64_t seed, Episode& ep) {
    std::span<const double> obs;
    try {
      obs = e.reset(seed);
    } catch (...) {
      note(kReset, at(0, seed) + ": reset threw: " + current_exception_text());
      return false;
    }
    if (e.elapsed_steps() != 0)
      note(kReset, at(0, seed) + ": elapsed_steps() is " + std::to_string(e.elapsed_steps()) + " after reset");
    if (obs.data() != e.observation().data() || obs.size() != e.observation().size())
      note(kReset, at(0, seed) + ": reset returned another span than observation()");
    return record(e, seed, 0, ep);
  }

  // Steps on from the episode's current point; stops after `stop_after` more steps if > 0.
  void play_on(Env& e, rng::Stream& actions, std::uint64_t seed, Episode& ep, int stop_after, bool probe_after_end) {
    const int limit = e.max_episode_steps();
    std::vector<double> action(static_cast<std::size_t>(e.action_dim()));
    for (int taken = 0; stop_after <= 0 || taken < stop_after; ++taken) {
      const int t = ep.steps + 1;
      StepResult r;
      try {
        r = step(e, actions, action);
      } catch (...) {
        note(kStep, at(t, seed) + ": step threw: " + current_exception_text());
        return;
      }
      ep.steps = t;
      if (!std::isfinite(r.reward)) note(kStep, at(t, seed) + ": the reward is " + round_trip_text(r.reward));
      if (e.elapsed_steps() != t)
        note(kTimeLimit, at(t, seed) + ": elapsed_steps() is " + std::to_string(e.elapsed_steps()));
      if (r.truncated != (t >= limit))
        note(kTimeLimit, at(t, seed) + ": truncated is " + (r.truncated ? "true" : "false") + " with a TimeLimit of " +
                             std::to_string(limit) + " steps");
      ep.bits.push_back(std::bit_cast<std::uint64_t>(r.reward));
      ep.bits.push_back((r.terminated ? 1U : 0U) | (r.truncated ? 2U : 0U));
      if (!record(e, seed, t, ep)) return;
      if (r.done()) {
        ep.complete = true;
        if (probe_after_end) probe(e, actions, action, seed, t);
        return;
      }
      if (t > limit) {
        note(kTimeLimit, at(t, seed) + ": the episode did not end at its TimeLimit of " + std::to_string(limit));
        return;
      }
    }
  }

 private:
  static StepResult step(Env& e, rng::Stream& actions, std::vector<double>& action) {
    if (e.action_type() == ActionType::kDiscrete) {
      const int n = e.num_actions();
      return e.step(std::min(n - 1, static_cast<int>(actions.uniform() * n)));
    }
    const std::span<const double> low = e.action_low(), high = e.action_high();
    for (std::size_t i = 0; i < action.size(); ++i) action[i] = actions.uniform(low[i], high[i]);
    return e.step(std::span<const double>(action));
  }

  void probe(Env& e, rng::Stream actions, std::vector<double>& action, std::uint64_t seed, int t) {
    try {
      (void)step(e, actions, action);
    } catch (...) {
      return;  // refused, as Gymnasium's order checker does
    }
    note(kAfterEnd, at(t, seed) +
                        " ended the episode, and a further step was accepted (spsarl never steps "
                        "an ended episode, but CustomEnv refuses it with std::logic_error)");
  }

  // The observation after `step`: its size, finite values, bounds; appended with the state.
  bool record(Env& e, std::uint64_t seed, int step, Episode& ep) {
    const std::span<const double> obs = e.observation();
    const std::span<const double> low = e.observation_low(), high = e.observation_high();
    if (obs.size() != low.size()) {
      note(kObservations, at(step, seed) + ": the observation has " + std::to_string(obs.size()) +
                              " values, its space " + std::to_string(low.size()));
      return false;
    }
    for (std::size_t i = 0; i < obs.size(); ++i) {
      if (!std::isfinite(obs[i]))
        note(kObservations, at(step, seed) + ": observation component " + std::to_string(i) + " is " + round_trip_text(obs[i]));
      else if (obs[i] < low[i] || obs[i] > high[i])
        note(kObservations, at(step, seed) + ": observation component " + std::to_string(i) + " = " + round_trip_text(obs[i]) +
                                " is outside its bounds [" + round_trip_text(low[i]) + ", " + round_trip_text(high[i]) + "]");
      ep.bits.push_back(std::bit_cast<std::uint64_t>(obs[i]));
    }
    for (const double s : e.state()) ep.bits.push_back(std::bit_cast<std::uint64_t>(s));
    return true;
  }

  std::array<std::optional<std::string>, kKinds> first_;
};

std::string describe(const Env& e, const Options& options) {
  std::string d = std::to_string(e.observation_dim()) + " observation components, ";
  d += e.action_type() == ActionType::kDiscrete ? std::to_string(e.num_actions()) + " discrete actions"
                                                : std::to_string(e.action_dim()) + "-dimensional continuous action";
  d += ", TimeLimit " + std::to_string(e.max_episode_steps()) + " steps";
  if (const std::optional<EnvSpec> spec = registered_spec(e.id())) {
    d += ", registered";
    std::string params;
    for (const auto& [name, value] : spec->params) {
      const auto it = options.params.find(name);
      params += (params.empty() ? "" : ", ") + name + "=" + round_trip_text(it != options.params.end() ? it->second : value);
    }
    if (!params.empty()) d += ", params " + params;
  } else {
    d += ", built-in";
  }
  return d;
}

}  // namespace

int EnvCheckReport::count(EnvCheckItem::Status s) const noexcept {
  return static_cast<int>(
      std::count_if(items.begin(), items.end(), [s](const EnvCheckItem& i) { return i.status == s; }));
}

namespace {

// The spec the instance describes (and the registered one's params) must be consistent.
void check_declared_spec(EnvCheckReport& report, const Env& e, std::string_view id) {
  const std::optional<EnvSpec> registered = registered_spec(id);
  EnvSpec described = spec_of(e);
  if (registered) described.params = registered->params;
  try {
    validate(described);
    report.items.push_back({Status::kOk, "spec",
                            registered ? "the instance matches its registered spec, which is consistent"
                                       : "the spaces the instance describes are consistent"});
  } catch (const std::exception& ex) {
    report.items.push_back({Status::kFail, "spec", ex.what()});
  }
}

// Replays of the first episode: on a new instance, on the same instance after the other
// episodes, and (from its middle) on a clone. Returns whether the clone could be checked.
bool check_replays(Checker& c, Env& e, std::string_view id, const Options& options, std::uint64_t seed,
                   const Episode& want) {
  std::unique_ptr<Env> fresh = make(id, options);
  const Episode again_new = c.play(*fresh, seed, false);
  const Episode again_same = c.play(e, seed, false);
  if (again_new.bits != want.bits)
    c.note(kDeterminism, "reset seed " + std::to_string(seed) + " gave another trajectory on a new instance");
  else if (again_same.bits != want.bits)
    c.note(kDeterminism, "reset seed " + std::to_string(seed) +
                             " gave another trajectory when replayed on the same instance after other episodes "
                             "(state kept between episodes?)");
  if (!want.complete || want.steps < 2) return false;
  Episode original;
  rng::Stream actions(seed, rng::Purpose::kAction);
  if (c.reset(e, seed, original)) {
    c.play_on(e, actions, seed, original, want.steps / 2, false);
    std::unique_ptr<Env> copy = e.clone();
    Episode cloned = original;
    rng::Stream clone_actions = actions;
    c.play_on(e, actions, seed, original, 0, false);
    c.play_on(*copy, clone_actions, seed, cloned, 0, false);
    if (cloned.bits != original.bits)
      c.note(kDeterminism, "a clone() taken at step " + std::to_string(want.steps / 2) + " of reset seed " +
                               std::to_string(seed) + " went on differently from the original");
  }
  return true;
}

// Different reset seeds must give different starts (the first record: observation and state).
void check_seed_spread(Checker& c, const Env& e, const std::vector<Episode>& played) {
  if (played.size() < 2) return;
  const std::size_t n = static_cast<std::size_t>(e.observation_dim()) + e.state().size();
  const std::vector<std::uint64_t>& first = played.front().bits;
  bool all_same = true;
  for (const Episode& ep : played)
    all_same &= ep.bits.size() >= n && first.size() >= n &&
                std::equal(ep.bits.begin(), ep.bits.begin() + static_cast<std::ptrdiff_t>(n), first.begin());
  if (all_same)
    c.note(kSeeds, "all " + std::to_string(played.size()) +
                       " reset seeds gave the same initial observation and state (does reset draw from its rng?)");
}

// One line per kind of check: its first problem, or what passed.
void summarise_checks(EnvCheckReport& report, const Checker& c, int episodes, std::uint64_t seed, long steps,
                      bool clone_checked) {
  const std::string played_text =
      std::to_string(episodes) + " episodes (reset seeds " + std::to_string(seed) +
      (episodes > 1 ? " .. " + std::to_string(seed + static_cast<std::uint64_t>(episodes) - 1) : "") + "), " +
      std::to_string(steps) + " steps with random actions";
  const std::array<std::string, kKinds> ok_text = {
      "every reset returned an observation of the declared size, elapsed_steps() 0",
      "every observation finite and inside the declared bounds",
      played_text + ": no step threw, every reward finite",
      "elapsed_steps() counts the steps; truncated exactly at the TimeLimit",
      "a step after the end of an episode is refused",
      std::string("the same reset seed gives the same trajectory, bit for bit (a new instance, the same one after "
                  "other episodes") +
          (clone_checked ? ", a clone() mid-episode)" : "; clone() not checked: the first episode had < 2 steps)"),
      episodes >= 2 ? "different reset seeds give different starts" : "one episode only: not checked"};
  for (int k = 0; k < kKinds; ++k) {
    const bool warn_only = k == kAfterEnd || k == kSeeds;
    if (const auto& problem = c.first(static_cast<Kind>(k)))
      report.items.push_back({warn_only ? Status::kWarn : Status::kFail, kNames[k], *problem});
    else
      report.items.push_back({Status::kOk, kNames[k], ok_text[k]});
  }
}

}  // namespace

EnvCheckReport check_env(std::string_view id, const Options& options, std::uint64_t seed, int episodes) {
  EnvCheckReport report;
  report.id = std::string(id);
  episodes = std::max(episodes, 1);
  std::unique_ptr<Env> e;
  try {
    e = make(id, options);
  } catch (...) {
    report.items.push_back({Status::kFail, "make", current_exception_text()});
    return report;
  }
  report.description = describe(*e, options);
  check_declared_spec(report, *e, id);

  Checker c;
  bool clone_checked = false;
  std::vector<Episode> played;
  long steps = 0;
  try {
    for (int i = 0; i < episodes; ++i) {
      played.push_back(c.play(*e, seed + static_cast<std::uint64_t>(i), true));
      steps += played.back().steps;
    }
    clone_checked = check_replays(c, *e, id, options, seed, played.front());
    check_seed_spread(c, *e, played);
  } catch (...) {
    report.items.push_back({Status::kFail, "clone", "make or clone threw: " + current_exception_text()});
  }
  summarise_checks(report, c, episodes, seed, steps, clone_checked);
  return report;
}

}  // namespace spsarl::env
