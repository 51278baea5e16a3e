// Progress reporting for `spsarl train`.
#include "app/progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>

#include "app/console.hpp"

namespace spsarl::app {

namespace {
constexpr std::size_t kWindow = 100;  // the paper scores the last 100 iterations
}

Progress::Progress(std::int64_t total_iterations, bool quiet, std::FILE* out)
    : total_(total_iterations), quiet_(quiet), tty_(isatty(fileno(out)) != 0), out_(out) {}

void Progress::on_iteration(const train::IterationStats& s, std::int64_t, const Eigen::VectorXd&) {
  if (std::isfinite(s.eval_return)) {
    recent_.push_back(s.eval_return);
    recent_sum_ += s.eval_return;
    if (recent_.size() > kWindow) {
      recent_sum_ -= recent_.front();
      recent_.pop_front();
    }
  }
  steps_ += s.episode_steps;
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const bool last = s.iteration + 1 >= total_;
  const auto every = tty_ ? std::chrono::milliseconds(100) : std::chrono::milliseconds(5000);
  if (!last && now - last_print_ < every) return;
  last_print_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double done = static_cast<double>(s.iteration + 1);
  const double eta = elapsed / done * (static_cast<double>(total_) - done);
  const double mean = recent_.empty() ? std::nan("") : recent_sum_ / static_cast<double>(recent_.size());
  const std::string line = fmt::format(
      "iter {:>6}/{}  eval {:>9.2f}  mean{} {:>9.2f}  {:>6.2f}M steps/s  ETA {:>5.0f}s", s.iteration + 1, total_,
      s.eval_return, recent_.size(), mean, elapsed > 0 ? static_cast<double>(steps_) / elapsed / 1e6 : 0.0, eta);
  if (tty_) {
    console::write(out_, "\r" + line + "\x1b[K");
    drew_ = true;
  } else {
    console::write(out_, line + "\n");
  }
}

void Progress::finish() {
  if (drew_) console::write(out_, "\n");
}

}  // namespace spsarl::app
