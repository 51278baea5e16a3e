// The live progress and final table of `spsarl sweep` (see sweep_display.hpp).
#include "app/sweep_display.hpp"

#include <fmt/format.h>
#include <sys/ioctl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include "app/console.hpp"

namespace spsarl::app {
namespace {

constexpr auto kTerminalEvery = std::chrono::milliseconds(200);
constexpr auto kPlainEvery = std::chrono::seconds(10);
constexpr auto kFirstLineWait = std::chrono::seconds(3);  // for every group to start its first run
constexpr std::size_t kTerminalRunLines = 8;              // running runs listed one per line on a terminal
constexpr std::size_t kPlainRunsListed = 16;              // and on one plain line

std::size_t terminal_width(std::FILE* out) {
  winsize w{};
  if (::ioctl(::fileno(out), TIOCGWINSZ, &w) == 0 && w.ws_col > 10) return w.ws_col;
  return 80;
}

// Cut to the terminal's width, so that no line wraps and the block's height stays known.
std::string fit(std::string line, std::size_t width) {
  if (line.size() >= width) line.resize(width - 1);
  return line;
}

std::string score_text(double x) { return std::isfinite(x) ? fmt::format("{:.2f}", x) : std::string("-"); }

}  // namespace

SweepDisplay::SweepDisplay(std::FILE* out) : SweepDisplay(out, ::isatty(::fileno(out)) != 0) {}
SweepDisplay::SweepDisplay(std::FILE* out, bool tty) : out_(out), tty_(tty) {}

void SweepDisplay::start(const std::vector<run::SweepRun>& runs) {
  names_.clear();
  iterations_.clear();
  for (const auto& r : runs) names_.push_back(r.name), iterations_.push_back(r.iterations);
  remaining_from_.assign(runs.size() + 1, 0);
  for (std::size_t i = runs.size(); i-- > 0;) remaining_from_[i] = remaining_from_[i + 1] + iterations_[i];
  start_ = std::chrono::steady_clock::now();
}

std::string SweepDisplay::duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  const auto t = static_cast<std::int64_t>(std::llround(s));
  if (t < 60) return fmt::format("{}s", t);
  if (t < 3600) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}h{:02}m", t / 3600, t % 3600 / 60);
}

std::vector<std::string> SweepDisplay::lines(const run::SweepProgress& p, double elapsed) const {
  const std::size_t total = names_.size();
  const std::size_t taken = std::min(total, p.finished + p.running.size());
  // Runs are handed out in order: the ones not started are exactly taken .. total-1.
  std::int64_t remaining = remaining_from_.empty() ? 0 : remaining_from_[taken];
  std::int64_t trained = p.trained_iterations;
  const auto now_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count();
  double slowest = 0;  // seconds the slowest running run still needs at its own pace
  for (const auto& r : p.running) {
    const std::int64_t left = std::max<std::int64_t>(0, (r.index < total ? iterations_[r.index] : 0) - r.iteration);
    const std::int64_t done = std::max<std::int64_t>(0, r.iteration - r.started_at);
    remaining += left;
    trained += done;
    const double seconds = static_cast<double>(now_ms - r.started_ms) / 1000.0;
    if (done > 0 && seconds > 0)
      slowest = std::max(slowest, static_cast<double>(left) * seconds / static_cast<double>(done));
  }
  // All groups together train `rate` iterations a second; the sweep ends no sooner than its
  // slowest running run does.
  std::string eta = "?";  // until a second of training says how fast it goes
  if (trained > 0 && elapsed >= 1.0)
    eta = duration(std::max(static_cast<double>(remaining) * elapsed / static_cast<double>(trained), slowest));
  std::vector<std::string> out{fmt::format("sweep: {}/{} runs done, {} running, {} left; ETA {} (elapsed {})",
                                           std::min(p.finished, total), total, p.running.size(), total - taken, eta,
                                           duration(elapsed))};
  for (const auto& r : p.running) {
    const bool known = r.index < total;
    out.push_back(fmt::format("  run {}/{} {}: iteration {}/{}", r.index + 1, total, known ? names_[r.index] : "?",
                              r.iteration, known ? iterations_[r.index] : 0));
  }
  return out;
}

void SweepDisplay::clear() {
  if (!tty_ || drawn_ == 0) return;
  console::write(out_, fmt::format("\x1b[{}F\x1b[J", drawn_));
  drawn_ = 0;
}

void SweepDisplay::tick(run::SweepProgressSource& source) {
  const auto now = std::chrono::steady_clock::now();
  const std::chrono::steady_clock::duration every =
      tty_ ? std::chrono::steady_clock::duration(kTerminalEvery) : std::chrono::steady_clock::duration(kPlainEvery);
  if (printed_ && now - last_ < every) return;
  const run::SweepProgress p = source.read();
  // A log's first plain line waits for the first iteration and for every group to have its run
  // (or a few seconds), so that it says something.
  const bool moving = p.finished > 0 || std::any_of(p.running.begin(), p.running.end(), [](const run::RunningRun& r) {
                        return r.iteration > r.started_at;
                      });
  const std::size_t unfinished = names_.size() - std::min(names_.size(), p.finished);
  const bool all_busy = p.running.size() >= std::min(p.groups, unfinished);
  if (!tty_ && !printed_ && !(moving && (all_busy || now - start_ >= kFirstLineWait))) return;
  last_ = now;
  printed_ = true;
  std::vector<std::string> text = lines(p, std::chrono::duration<double>(now - start_).count());
  if (tty_) {
    const std::size_t width = terminal_width(out_);
    if (text.size() > kTerminalRunLines + 1) {
      const std::size_t more = text.size() - kTerminalRunLines - 1;
      text.resize(kTerminalRunLines + 1);
      text.push_back(fmt::format("  ... and {} more running", more));
    }
    std::string block = drawn_ > 0 ? fmt::format("\x1b[{}F\x1b[J", drawn_) : std::string();
    for (const auto& l : text) block += fit(l, width) + "\n";
    console::write(out_, block);
    drawn_ = text.size();
    return;
  }
  std::string line = text.front();
  for (std::size_t i = 1; i < text.size() && i <= kPlainRunsListed; ++i)
    line += (i == 1 ? "; running:" : ",") + text[i].substr(1);
  if (text.size() > kPlainRunsListed + 1) line += fmt::format(", and {} more", text.size() - kPlainRunsListed - 1);
  console::write(out_, line + "\n");
}

void SweepDisplay::summary(const std::vector<run::SweepSummaryRow>& rows) {
  clear();
  std::size_t width = 3;
  for (const auto& r : rows) width = std::max(width, r.name.size());
  std::string table = fmt::format(
      "sweep: final scores ({} runs; score: mean eval_return of the last 100 iterations)\n"
      "{:<{}}  {:<11}  {:>15}  {:>12}  {:>12}\n",
      rows.size(), "run", width, "status", "iterations", "final eval", "score");
  for (const auto& r : rows)
    table += fmt::format("{:<{}}  {:<11}  {:>15}  {:>12}  {:>12}\n", r.name, width, r.status,
                         fmt::format("{}/{}", r.iterations, r.planned_iterations), score_text(r.final_eval),
                         score_text(r.mean_last_100));
  console::write(out_, table);
}

}  // namespace spsarl::app
