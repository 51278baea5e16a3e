// spsarl's own lock files (spsarl/core/owner_lock.hpp): taken, refused while their owner lives,
// taken over when it is gone, removed only by their owner.
#include "spsarl/core/owner_lock.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <string>

namespace spsarl {
namespace {

namespace fs = std::filesystem;

class OwnerLockTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("spsarl-owner-lock-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  [[nodiscard]] fs::path target() const { return dir_ / "run.h5"; }
  [[nodiscard]] fs::path lock() const { return OwnerLock::lock_path(target()); }
  void write_lock(const std::string& host, long pid) const {
    std::ofstream(lock()) << "spsarl-lock 1\nhost=" << host << "\npid=" << pid
                          << "\nstart_ticks=1\nslurm_job=\nslurm_restart=\nsince=2000-01-01T00:00:00Z\n";
  }
  [[nodiscard]] std::string read_lock() const {
    std::ifstream in(lock());
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  static std::string host() {
    char buf[256] = {};
    ::gethostname(buf, sizeof buf - 1);
    return buf;
  }
  fs::path dir_;
};

TEST_F(OwnerLockTest, HeldWhileAliveAndRemovedAfter) {
  {
    const OwnerLock held = OwnerLock::acquire(target(), "run log");
    ASSERT_TRUE(fs::exists(lock()));
    const std::optional<LockOwner> owner = parse_lock(read_lock());
    ASSERT_TRUE(owner.has_value());
    EXPECT_EQ(owner->pid, static_cast<long>(::getpid()));
    EXPECT_EQ(owner->host, host());
    EXPECT_FALSE(owner->start_ticks.empty());
  }
  EXPECT_FALSE(fs::exists(lock()));
}

TEST_F(OwnerLockTest, ALiveOwnerIsRefusedByName) {
  const OwnerLock held = OwnerLock::acquire(target(), "run log");
  try {
    (void)OwnerLock::acquire(target(), "run log");
    FAIL() << "a second lock was granted";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("is being written by another spsarl (pid " + std::to_string(::getpid()) + " on this host"),
              std::string::npos)
        << m;
    EXPECT_NE(m.find("Nothing was changed"), std::string::npos) << m;
  }
}

TEST_F(OwnerLockTest, ADeadOwnersLockIsTakenOver) {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::waitpid(child, nullptr, 0);  // dead and reaped: its pid names no process
  write_lock(host(), child);
  std::string note;
  const OwnerLock held = OwnerLock::acquire(target(), "run log", &note);
  EXPECT_NE(note.find("removed the stale lock of pid " + std::to_string(child)), std::string::npos) << note;
  EXPECT_EQ(parse_lock(read_lock())->pid, static_cast<long>(::getpid()));
}

TEST_F(OwnerLockTest, AnExitedButUnreapedOwnerIsGone) {
  const pid_t child = ::fork();
  if (child == 0) ::_exit(0);
  ASSERT_GT(child, 0);
  ::usleep(200000);  // a zombie now: kill(pid, 0) still succeeds
  write_lock(host(), child);
  std::string note;
  EXPECT_NO_THROW((void)OwnerLock::acquire(target(), "run log", &note));
  EXPECT_FALSE(note.empty());
  ::waitpid(child, nullptr, 0);
}

TEST_F(OwnerLockTest, AReusedPidIsGone) {
  write_lock(host(), static_cast<long>(::getppid()));  // alive, but started at another time than "1"
  std::string note;
  EXPECT_NO_THROW((void)OwnerLock::acquire(target(), "run log", &note));
  EXPECT_FALSE(note.empty());
}

TEST_F(OwnerLockTest, AnotherHostsLockIsRefusedAndKept) {
  write_lock("another-node", 4242);
  const std::string before = read_lock();
  try {
    (void)OwnerLock::acquire(target(), "run log");
    FAIL() << "another host's lock was taken over";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("pid 4242 on host another-node"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("remove " + lock().string()), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_lock(), before);
}

TEST_F(OwnerLockTest, AnEmptyLockLeftByAKilledProcessIsTakenOver) {
  std::ofstream(lock()).close();
  std::string note;
  EXPECT_NO_THROW((void)OwnerLock::acquire(target(), "run log", &note));
  EXPECT_NE(note.find("unreadable lock file"), std::string::npos) << note;
}

TEST_F(OwnerLockTest, OnlyItsOwnerRemovesIt) {
  {
    const OwnerLock held = OwnerLock::acquire(target(), "run log");
    write_lock("another-node", 1);  // taken over meanwhile (by hand, say)
  }
  EXPECT_TRUE(fs::exists(lock()));
}

TEST_F(OwnerLockTest, AMissingDirectoryNamesTheTarget) {
  try {
    (void)OwnerLock::acquire(dir_ / "missing" / "run.h5", "run log");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("run log " + (dir_ / "missing" / "run.h5").string() + ": cannot create file"),
              std::string::npos)
        << e.what();
  }
}

TEST(ParseLock, RefusesWhatIsNotALock) {
  EXPECT_FALSE(parse_lock("").has_value());
  EXPECT_FALSE(parse_lock("hello\n").has_value());
  EXPECT_FALSE(parse_lock("spsarl-lock 1\nhost=a\n").has_value());         // no pid
  EXPECT_FALSE(parse_lock("spsarl-lock 1\nhost=a\npid=12x\n").has_value());  // not a number
  EXPECT_TRUE(parse_lock("spsarl-lock 1\nhost=a\npid=12\n").has_value());
}

}  // namespace
}  // namespace spsarl
