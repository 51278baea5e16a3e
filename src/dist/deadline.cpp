// Deadlines for the collectives: a rank that stops answering (SIGSTOP, a hang, a lost node) must
// not hang the job without a word. The root waits at most run.rank_timeout_s, then pings every
// rank (point-to-point, beside the collectives) and names those that do not answer; the caller stops the run as
// interrupted (it resumes from its last checkpoint).
#include <fmt/format.h>

#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "communicator_impl.hpp"

namespace spsarl::dist {
namespace {

// Point-to-point messages never match a collective's (MPI keeps the two apart on one
// communicator), and spsarl sends no other point-to-point messages.
constexpr int kPingTag = 0x5350, kAnswerTag = 0x5351;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A worker answers the root's ping from inside any wait of its own.
void answer_pings(Communicator::Impl& c) {
  if (c.rank == 0) return;
  int pinged = 0;
  check(MPI_Iprobe(0, kPingTag, c.comm, &pinged, MPI_STATUS_IGNORE), "MPI_Iprobe");
  if (!pinged) return;
  int token = 0;
  check(MPI_Recv(&token, 1, MPI_INT, 0, kPingTag, c.comm, MPI_STATUS_IGNORE), "MPI_Recv");
  check(MPI_Send(&token, 1, MPI_INT, 0, kAnswerTag, c.comm), "MPI_Send");  // one int: sent eagerly
}

// The root's last step: who still answers? A rank busy in an episode answers once it reaches its
// next wait, so the grace period is a fraction of the deadline (0.5 s to 5 s).
[[noreturn]] void name_the_silent(Communicator::Impl& c, double waited, const char* what) {
  std::vector<MPI_Request> pings(static_cast<std::size_t>(c.size - 1), MPI_REQUEST_NULL);
  std::vector<int> token(static_cast<std::size_t>(c.size), 1);
  for (int r = 1; r < c.size; ++r)
    check(MPI_Isend(&token[static_cast<std::size_t>(r)], 1, MPI_INT, r, kPingTag, c.comm,
                    &pings[static_cast<std::size_t>(r - 1)]),
          "MPI_Isend");
  std::vector<bool> answered(static_cast<std::size_t>(c.size), false);
  answered[0] = true;
  int left = c.size - 1;
  const double grace = std::min(5.0, std::max(0.5, c.deadline_s / 4));
  for (const auto start = Clock::now(); left > 0 && seconds_since(start) < grace;) {
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(MPI_ANY_SOURCE, kAnswerTag, c.comm, &flag, &st), "MPI_Iprobe");
    if (!flag) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    int got = 0;
    check(MPI_Recv(&got, 1, MPI_INT, st.MPI_SOURCE, kAnswerTag, c.comm, MPI_STATUS_IGNORE), "MPI_Recv");
    if (!answered[static_cast<std::size_t>(st.MPI_SOURCE)]) --left;
    answered[static_cast<std::size_t>(st.MPI_SOURCE)] = true;
  }
  std::string silent;
  for (int r = 1; r < c.size; ++r)
    if (!answered[static_cast<std::size_t>(r)]) silent += (silent.empty() ? "" : ", ") + std::to_string(r);
  // The pings to silent ranks stay pending: the job is about to end.
  if (silent.empty())
    throw RankTimeout(fmt::format("{} took over {:.0f} s (run.rank_timeout_s = {:g}), although every rank answers: "
                                  "an episode longer than the deadline? Raise run.rank_timeout_s",
                                  what, waited, c.deadline_s));
  throw RankTimeout(fmt::format("no word from rank(s) {} for {:.0f} s in {} (run.rank_timeout_s = {:g}): stopped "
                                "(SIGSTOP), hung, or its node was lost",
                                silent, waited, what, c.deadline_s));
}

}  // namespace

void wait_collective(Communicator::Impl& c, MPI_Request& req, const char* what) {
  if (c.deadline_s <= 0 || c.size == 1) {
    check(MPI_Wait(&req, MPI_STATUS_IGNORE), what);
    return;
  }
  const double limit = c.rank == 0 ? c.deadline_s : 2 * c.deadline_s;
  const auto start = Clock::now();
  for (unsigned polls = 1;; ++polls) {
    int done = 0;
    check(MPI_Test(&req, &done, MPI_STATUS_IGNORE), what);
    if (done) return;
    // Spin as MPI_Wait would (an iteration's exchange takes microseconds); look at the clock and
    // for pings every 256 polls, and after a second of waiting stop burning the core.
    if (polls % 256 != 0) continue;
    answer_pings(c);
    const double waited = seconds_since(start);
    if (waited > 1.0) std::this_thread::sleep_for(std::chrono::microseconds(500));
    if (waited <= limit) continue;
    if (c.rank == 0) name_the_silent(c, waited, what);
    throw RankTimeout(fmt::format("rank {}: no word from the other ranks for {:.0f} s in {} (run.rank_timeout_s = {:g})",
                                  c.rank, waited, what, c.deadline_s));
  }
}

void Communicator::set_deadline(double seconds) noexcept { impl_->deadline_s = seconds; }

}  // namespace spsarl::dist
