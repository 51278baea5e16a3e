// The sweep's progress board: a CounterWindow over the world under MPI, a struct serially.
#include "sweep_progress.hpp"

#include <algorithm>
#include <chrono>

#include "dist/counters.hpp"
#include "spsarl/dist/mpi_session.hpp"

namespace spsarl::run::detail {
namespace {

std::int64_t now_ms() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Slots of every group root's rank (the others' stay zero), and two sums on world rank 0.
enum Slot : int {
  kRun = 0,        // 1 + index of the run the group trains; 0: none
  kIteration = 1,  // iterations done of that run
  kStartedAt = 2,  // where this session started it
  kDone = 3,       // 1: the group takes no more runs
  kFinished = 4,   // rank 0: runs finished
  kTrained = 5,    // rank 0: iterations trained in finished runs
  kStartedMs = 6,  // when the group started its run (system clock, ms: comparable across nodes)
  kSlots = 7
};

class LocalBoard final : public ProgressBoard {
 public:
  void start_run(std::size_t index, std::int64_t at) override {
    current_ = RunningRun{index, at, at, now_ms()};
    running_ = true;
  }
  void iteration(std::int64_t done) override { current_.iteration = done; }
  void end_run(std::int64_t trained) override {
    running_ = false;
    ++p_.finished;
    p_.trained_iterations += trained;
  }
  void group_done() override {}
  bool all_done() override { return true; }
  SweepProgress read() override {
    SweepProgress p = p_;
    if (running_) p.running.push_back(current_);
    return p;
  }

 private:
  SweepProgress p_;
  RunningRun current_;
  bool running_ = false;
};

class WindowBoard final : public ProgressBoard {
 public:
  WindowBoard(dist::Communicator& world, int group_size)
      : window_(world, kSlots,
                "MPI_Win_allocate (the sweep's progress board; on a TCP-only OpenMPI 4 cluster add --mca osc pt2pt)"),
        rank_(world.rank()),
        ranks_(world.size()),
        group_size_(std::max(1, std::min(group_size, world.size()))) {}
  void start_run(std::size_t index, std::int64_t at) override {
    window_.store(rank_, kIteration, at);
    window_.store(rank_, kStartedAt, at);
    window_.store(rank_, kStartedMs, now_ms());
    window_.store(rank_, kRun, static_cast<std::int64_t>(index) + 1);
  }
  void iteration(std::int64_t done) override { window_.store(rank_, kIteration, done); }
  void end_run(std::int64_t trained) override {
    // The sums first: a reader may count the run as running and finished for a moment, never as neither.
    (void)window_.fetch_add(0, kTrained, trained);
    (void)window_.fetch_add(0, kFinished, 1);
    window_.store(rank_, kRun, 0);
  }
  void group_done() override { window_.store(rank_, kDone, 1); }
  bool all_done() override {
    for (int r = 0; r < ranks_; r += group_size_)
      if (window_.fetch_add(r, kDone, 0) == 0) return false;
    return true;
  }
  SweepProgress read() override {
    SweepProgress p;
    for (int r = 0; r < ranks_; r += group_size_) {
      const std::int64_t run = window_.fetch_add(r, kRun, 0);
      if (run == 0) continue;
      p.running.push_back(RunningRun{static_cast<std::size_t>(run - 1), window_.fetch_add(r, kIteration, 0),
                                     window_.fetch_add(r, kStartedAt, 0), window_.fetch_add(r, kStartedMs, 0)});
    }
    p.groups = static_cast<std::size_t>((ranks_ + group_size_ - 1) / group_size_);
    p.trained_iterations = window_.fetch_add(0, kTrained, 0);
    p.finished = static_cast<std::size_t>(window_.fetch_add(0, kFinished, 0));
    return p;
  }

 private:
  dist::CounterWindow window_;
  int rank_, ranks_, group_size_;
};

}  // namespace

std::unique_ptr<ProgressBoard> ProgressBoard::make(dist::Communicator* world, int group_size) {
  if (world == nullptr) return std::make_unique<LocalBoard>();
  return std::make_unique<WindowBoard>(*world, group_size);
}

}  // namespace spsarl::run::detail
