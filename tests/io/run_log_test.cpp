// Tests of the HDF5 run log (spsarl::io::RunLog, read_run): round trip, open modes, resume,
// damaged files, crash safety under kill -9, unwritable paths, and the schema as h5py sees it.
#include "spsarl/runlog/run_log.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>

namespace spsarl::io {
namespace {

namespace fs = std::filesystem;

constexpr const char* kPython = "/usr/bin/python3";

/// A fresh directory per test, removed afterwards.
class RunLogTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("spsarl_run_log_test_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

RunInfo make_info(const std::string& name = "acrobot_stochastic-all-seed3") {
  RunInfo info;
  info.name = name;
  info.config_toml = "[env]\nname = \"acrobot\"\n# \xce\xb8 is theta\n[spsa]\na = 0.1\n";
  info.config_hash = "0123456789abcdef";
  info.spsarl_version = "0.1.0-test";
  info.seed = 0xFFFF'FFFF'FFFF'FFF3ULL;  // above 2^63: must survive as uint64
  info.method = "spsa";
  info.variant = "all";
  info.resolved = {
      {"env.name", "acrobot"}, {"spsa.a", "0.1"}, {"esn.reservoir", "100"}, {"a.first_alphabetically", "x"}};
  info.config_resolved_toml = "[env]\nname = \"acrobot\"\n";
  info.session = SessionInfo{"0.1.0-test",
                             "0123abc",
                             "0123abc-dirty",
                             "Release",
                             "GNU 12.2.0",
                             "spsarl train --config 'a b.toml' --out r.h5",
                             "node-1",
                             "2026-12-16T09:55:42Z",
                             4,
                             0};
  info.layout = {{"W_s", 0, 4, 6}, {"W_h", 24, 4, 4}, {"W_a", 40, 3, 4}};
  info.theta_initial = Eigen::VectorXd::LinSpaced(52, -1.0, 1.0);
  return info;
}

IterationStats make_record(std::int64_t i, double salt = 0.0) {
  IterationStats r;
  r.iteration = i;
  r.l_k = 0.1 / static_cast<double>(i + 1) + salt;
  r.c_k = 0.01 + salt;
  r.f_plus = -100.0 + static_cast<double>(i);
  r.f_minus = -101.0 + static_cast<double>(i);
  r.eval_return = -99.5 + static_cast<double>(i) + salt;
  r.eval_steps = 500 + i;
  r.episode_steps = 10'000'000'000LL + i;  // beyond int32
  r.wall_time = 0.25 * static_cast<double>(i);
  r.active_block = static_cast<std::int32_t>(i % 4) - 1;
  r.gradient_norm = 1e-300 * static_cast<double>(i + 1);
  return r;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

bool have_h5py() {
  if (::access(kPython, X_OK) != 0) return false;
  return std::system((std::string(kPython) + " -c 'import h5py' >/dev/null 2>&1").c_str()) == 0;
}

/// Runs a Python script with the given arguments; returns its exit status.
int run_python(const fs::path& dir, const std::string& script, const std::string& args) {
  const fs::path file = dir / "check.py";
  write_bytes(file, script);
  const std::string cmd = std::string(kPython) + " " + file.string() + " " + args;
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

/// Writes `n` rows into a new log and closes it.
void write_log(const fs::path& p, std::int64_t n, const RunInfo& info = make_info()) {
  RunLog log = RunLog::open(p, info, OpenMode::kCreate);
  for (std::int64_t i = 0; i < n; ++i) log.append(make_record(i));
  log.close();
}

TEST_F(RunLogTest, RoundTripsEveryField) {
  const fs::path p = dir_ / "run.h5";
  const RunInfo info = make_info();
  const Eigen::VectorXd theta_final = Eigen::VectorXd::Constant(52, 0.5);
  {
    RunLog log = RunLog::open(p, info, OpenMode::kCreate);
    EXPECT_EQ(log.path(), p);
    EXPECT_EQ(log.rows(), 0);
    for (std::int64_t i = 0; i < 600; ++i) log.append(make_record(i));  // > 2 chunks
    EXPECT_EQ(log.rows(), 600);
    log.set_attribute("wire_bytes_total", "123456789012");
    log.set_attribute("eval_seconds", 1.5);
    log.set_attribute("eval_seconds", 2.5);  // replaces
    log.write_vector("bytes_per_rank", std::vector<double>{1.0, 2.0, 3.0}, "bytes", "per rank");
    log.write_vector("empty", std::vector<double>{}, "1", "nothing");
    log.write_vector("counts", std::vector<std::int64_t>{9'007'199'254'740'993LL, -1}, "1", "exact int64");
    log.set_attribute("ranks_seen", std::int64_t{9'007'199'254'740'993LL});  // not exact as a double
    log.write_theta_final(theta_final);
    log.set_status("completed", "reached max_iterations", 599);
  }  // the destructor closes

  const RunContents c = read_run(p);
  EXPECT_EQ(c.info.name, info.name);
  EXPECT_EQ(c.info.config_toml, info.config_toml);
  EXPECT_EQ(c.info.config_resolved_toml, info.config_resolved_toml);
  EXPECT_EQ(c.info.config_hash, info.config_hash);
  EXPECT_EQ(c.info.session.command_line, info.session.command_line);
  EXPECT_EQ(c.info.session.git_describe, "0123abc-dirty");
  EXPECT_EQ(c.info.session.ranks, 4);
  ASSERT_EQ(c.sessions.size(), 1u);
  EXPECT_EQ(c.sessions[0].host, "node-1");
  EXPECT_EQ(c.sessions[0].start_time_utc, "2026-12-16T09:55:42Z");
  EXPECT_EQ(c.sessions[0].spsarl_version, "0.1.0-test");
  EXPECT_EQ(c.info.spsarl_version, info.spsarl_version);
  EXPECT_EQ(c.info.seed, info.seed);
  EXPECT_EQ(c.info.method, info.method);
  EXPECT_EQ(c.info.variant, info.variant);
  EXPECT_EQ(c.info.resolved, info.resolved);  // in the config's order
  ASSERT_EQ(c.info.layout.size(), info.layout.size());
  for (std::size_t b = 0; b < info.layout.size(); ++b) {
    EXPECT_EQ(c.info.layout[b].name, info.layout[b].name);
    EXPECT_EQ(c.info.layout[b].offset, info.layout[b].offset);
    EXPECT_EQ(c.info.layout[b].rows, info.layout[b].rows);
    EXPECT_EQ(c.info.layout[b].cols, info.layout[b].cols);
  }
  EXPECT_EQ(c.info.theta_initial, info.theta_initial);
  ASSERT_TRUE(c.theta_final.has_value());
  EXPECT_EQ(*c.theta_final, theta_final);
  ASSERT_EQ(c.rows.size(), 600u);
  for (std::int64_t i = 0; i < 600; ++i) EXPECT_EQ(c.rows[i], make_record(i)) << "row " << i;
  EXPECT_EQ(c.status, "completed");
  EXPECT_EQ(c.status_message, "reached max_iterations");
  EXPECT_EQ(c.status_iteration, 599);
  EXPECT_EQ(c.text_attributes.at("wire_bytes_total"), "123456789012");
  EXPECT_EQ(c.number_attributes.at("eval_seconds"), 2.5);
  EXPECT_EQ(c.integer_attributes.at("ranks_seen"), 9'007'199'254'740'993LL);
  EXPECT_EQ(c.integer_attributes.size(), 1u);
  EXPECT_EQ(c.text_attributes.size(), 1u);
  EXPECT_EQ(c.number_attributes.size(), 2u);  // integers are numbers too
  EXPECT_EQ(c.vectors.at("bytes_per_rank"), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(c.vectors.at("counts").size(), 2u);
  EXPECT_TRUE(c.vectors.at("empty").empty());
}

TEST_F(RunLogTest, NewLogStartsRunningWithoutThetaFinal) {
  const fs::path p = dir_ / "run.h5";
  RunInfo info = make_info();
  info.spsarl_version.clear();  // filled in with the library's version
  info.layout.clear();
  info.theta_initial.resize(0);
  info.resolved.clear();
  write_log(p, 0, info);
  const RunContents c = read_run(p);
  EXPECT_EQ(c.status, "running");
  EXPECT_EQ(c.status_iteration, -1);
  EXPECT_FALSE(c.theta_final.has_value());
  EXPECT_FALSE(c.info.spsarl_version.empty());
  EXPECT_TRUE(c.info.layout.empty());
  EXPECT_EQ(c.info.theta_initial.size(), 0);
  EXPECT_TRUE(c.rows.empty());
}

TEST_F(RunLogTest, CreateRefusesExistingFileAndLeavesItUntouched) {
  const fs::path junk = dir_ / "junk.h5";
  write_bytes(junk, "precious bytes that are not HDF5");
  const fs::path log = dir_ / "log.h5";
  write_log(log, 3);
  for (const fs::path& p : {junk, log}) {
    const std::string before = read_bytes(p);
    try {
      RunLog::open(p, make_info(), OpenMode::kCreate);
      FAIL() << "kCreate opened an existing file";
    } catch (const RunLogExistsError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p.string()), std::string::npos) << what;
      EXPECT_NE(what.find("exists"), std::string::npos) << what;
      EXPECT_NE(what.find("--overwrite"), std::string::npos) << what;
      EXPECT_EQ(e.path(), p);
    }
    EXPECT_EQ(read_bytes(p), before);
  }
}

TEST_F(RunLogTest, OverwriteReplacesExistingFile) {
  const fs::path p = dir_ / "run.h5";
  // Only a run log (or an empty file) is replaced: other contents are refused, named, unchanged.
  write_bytes(p, "old contents, not HDF5");
  try {
    RunLog::open(p, make_info(), OpenMode::kOverwrite);
    ADD_FAILURE() << "replaced a text file";
  } catch (const RunLogError& e) {
    EXPECT_NE(std::string(e.what()).find("is a text file, not an spsarl run log"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_bytes(p), "old contents, not HDF5");
  write_bytes(p, "");
  {
    RunLog log = RunLog::open(p, make_info(), OpenMode::kOverwrite);
    log.append(make_record(1));
  }
  EXPECT_EQ(read_run(p).rows.size(), 1u);
  {
    RunLog log = RunLog::open(p, make_info("other"), OpenMode::kOverwrite);  // a log of another run
    log.append(make_record(7));
  }
  const RunContents c = read_run(p);
  EXPECT_EQ(c.info.name, "other");
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_EQ(c.rows[0], make_record(7));
}

TEST_F(RunLogTest, ResumeTruncateThenAppendContinuesWithoutDuplicates) {
  const fs::path p = dir_ / "run.h5";
  write_log(p, 10);
  {
    // A checkpoint taken after row 6: rows 6..9 are redone, with different values.
    RunLog log = RunLog::open(p, make_info(), OpenMode::kResume);
    EXPECT_EQ(log.rows(), 10);
    log.truncate(6);
    EXPECT_EQ(log.rows(), 6);
    for (std::int64_t i = 6; i < 12; ++i) log.append(make_record(i, /*salt=*/1.0));
    EXPECT_EQ(log.rows(), 12);
    EXPECT_THROW(log.truncate(13), RunLogError);
    EXPECT_THROW(log.truncate(-1), RunLogError);
  }
  const RunContents c = read_run(p);
  ASSERT_EQ(c.rows.size(), 12u);
  for (std::int64_t i = 0; i < 12; ++i) {
    EXPECT_EQ(c.rows[i].iteration, i);
    EXPECT_EQ(c.rows[i], make_record(i, i < 6 ? 0.0 : 1.0)) << "row " << i;
  }
  EXPECT_EQ(c.info.config_toml, make_info().config_toml);  // RunInfo is not rewritten
}

// The resume's copy (open_resume_copy): every change goes to RUN.h5.new.<pid>; publish() renames it
// over the log, keeping the log's mode; a copy never published leaves the log byte-identical.
TEST_F(RunLogTest, ResumeCopyChangesTheLogOnlyWhenPublished) {
  const fs::path p = dir_ / "run.h5";
  write_log(p, 10);
  fs::permissions(p, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);  // 0640
  const std::string before = read_bytes(p);
  const auto copies = [&] {
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir_)) n += e.path().filename().string().starts_with("run.h5.new.");
    return n;
  };
  {
    RunLog log = RunLog::open_resume_copy(p, make_info());
    EXPECT_NE(log.path(), p);  // the copy's name until publish()
    EXPECT_EQ(copies(), 1);
    log.truncate(4);
    log.set_status("running", "resumed", 4);
  }  // destroyed unpublished: the copy goes, the log is as it was
  EXPECT_EQ(read_bytes(p), before);
  EXPECT_EQ(copies(), 0);
  {
    RunLog log = RunLog::open_resume_copy(p, make_info());
    log.truncate(4);
    log.publish();
    EXPECT_EQ(log.path(), p);
    EXPECT_EQ(copies(), 0);
    log.append(make_record(4, 1.0));  // after publish(): the log itself, as in a fresh run
    log.close();
  }
  EXPECT_EQ(fs::status(p).permissions() & fs::perms::mask,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  const RunContents c = read_run(p);
  ASSERT_EQ(c.rows.size(), 5u);
  EXPECT_EQ(c.rows[3], make_record(3));
  EXPECT_EQ(c.rows[4], make_record(4, 1.0));
}

TEST_F(RunLogTest, ResumeCopyRefusesAnotherRunAndLeavesNoCopy) {
  const fs::path p = dir_ / "run.h5";
  write_log(p, 2);
  const std::string before = read_bytes(p);
  EXPECT_THROW(RunLog::open_resume_copy(p, make_info("other")), RunLogMismatchError);
  EXPECT_THROW(RunLog::open_resume_copy(dir_ / "missing.h5", make_info()), RunLogError);
  EXPECT_EQ(read_bytes(p), before);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator{}), 1);
}

TEST_F(RunLogTest, ResumeTruncateToZero) {
  const fs::path p = dir_ / "run.h5";
  write_log(p, 300);
  {
    RunLog log = RunLog::open(p, make_info(), OpenMode::kResume);
    log.truncate(0);
    log.append(make_record(0, 2.0));
  }
  const RunContents c = read_run(p);
  ASSERT_EQ(c.rows.size(), 1u);
  EXPECT_EQ(c.rows[0], make_record(0, 2.0));
}

TEST_F(RunLogTest, ResumeRefusesAnotherRun) {
  const fs::path p = dir_ / "run.h5";
  write_log(p, 2);
  const std::string before = read_bytes(p);
  try {
    RunLog::open(p, make_info("cartpole-output-seed1"), OpenMode::kResume);
    FAIL() << "resumed another run";
  } catch (const RunLogMismatchError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("acrobot_stochastic-all-seed3"), std::string::npos) << what;
    EXPECT_NE(what.find("cartpole-output-seed1"), std::string::npos) << what;
    EXPECT_NE(what.find(p.string()), std::string::npos) << what;
  }
  EXPECT_EQ(read_bytes(p), before);
}

TEST_F(RunLogTest, ResumeOfMissingFileIsAnError) {
  const fs::path p = dir_ / "missing.h5";
  try {
    RunLog::open(p, make_info(), OpenMode::kResume);
    FAIL() << "resumed a missing file";
  } catch (const RunLogError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_THROW(read_run(p), RunLogError);
}

TEST_F(RunLogTest, ResumeRefusesHdf5FileThatIsNotAnSpsarlLog) {
  if (!have_h5py()) GTEST_SKIP() << "needs /usr/bin/python3 with h5py to make a foreign HDF5 file";
  const fs::path p = dir_ / "foreign.h5";
  ASSERT_EQ(run_python(dir_, "import h5py, sys\nh5py.File(sys.argv[1], 'w')['x'] = [1, 2]\n", p.string()), 0);
  try {
    RunLog::open(p, make_info(), OpenMode::kResume);
    FAIL() << "resumed a foreign HDF5 file";
  } catch (const RunLogFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("not an spsarl run log"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_run(p), RunLogFormatError);
}

TEST_F(RunLogTest, StatusAndThetaFinalCanBeReplaced) {
  const fs::path p = dir_ / "run.h5";
  {
    RunLog log = RunLog::open(p, make_info(), OpenMode::kCreate);
    log.set_status("running", "", 0);
    log.write_theta_final(Eigen::VectorXd::Constant(52, 1.0));
    log.write_theta_final(Eigen::VectorXd::Constant(3, 2.0));  // other length: replaced
    log.set_status("diverged", "F(theta) is NaN", 17);
    EXPECT_THROW(log.set_status("exploded", "", 0), RunLogError);
    EXPECT_THROW(log.set_attribute("status", "x"), RunLogError);
    EXPECT_THROW(log.set_attribute("seed", 1.0), RunLogError);
    EXPECT_THROW(log.write_vector("theta_final", std::vector<double>{1.0}, "", ""), RunLogError);
    EXPECT_THROW(log.write_vector("sessions", std::vector<std::int64_t>{1}, "", ""), RunLogError);
    EXPECT_THROW(log.write_vector("a/b", std::vector<double>{1.0}, "", ""), RunLogError);
    EXPECT_THROW(log.set_attribute("command_line", "x"), RunLogError);
    EXPECT_THROW(log.set_attribute("ranks", std::int64_t{2}), RunLogError);
  }
  const RunContents c = read_run(p);
  EXPECT_EQ(c.status, "diverged");
  EXPECT_EQ(c.status_message, "F(theta) is NaN");
  EXPECT_EQ(c.status_iteration, 17);
  ASSERT_TRUE(c.theta_final.has_value());
  EXPECT_EQ(*c.theta_final, Eigen::VectorXd::Constant(3, 2.0));
}

// theta_best: absent until written, [0] while there is no best, then θ_best rewritten in place
// (the file does not grow by a θ per write), and attribute-only updates keep the values.
TEST_F(RunLogTest, ThetaBestIsRewrittenInPlaceAndReadBack) {
  const fs::path p = dir_ / "run.h5";
  const Eigen::Index n = 4000;
  RunInfo info = make_info();
  RunLog log = RunLog::open(p, info, OpenMode::kCreate);
  log.flush();
  EXPECT_FALSE(read_run(p).theta_best.has_value());  // a log before θ_best was tracked looks so
  BestTheta b{.first_iteration = 0,
              .next_iteration = 0,
              .iteration = -1,
              .eval_return = std::numeric_limits<double>::quiet_NaN(),
              .theta = Eigen::VectorXd::Zero(n),
              .observation_stats = Eigen::VectorXd::Zero(7)};
  log.write_theta_best(b);
  {
    const RunContents c = read_run(p);
    ASSERT_TRUE(c.theta_best.has_value());
    EXPECT_FALSE(c.theta_best->found());
    EXPECT_EQ(c.theta_best->theta.size(), 0);  // the preallocated zeros are not written
    EXPECT_EQ(c.theta_best->observation_stats.size(), 0);
    EXPECT_TRUE(c.vectors.empty());  // not taken for a write_vector extra
  }
  b.iteration = 2, b.eval_return = -7.25, b.next_iteration = 3, b.theta = Eigen::VectorXd::LinSpaced(n, 0.0, 1.0);
  log.write_theta_best(b);
  const auto size_after_first = fs::file_size(p);
  for (int i = 0; i < 10; ++i) {
    b.iteration = 5 + i, b.next_iteration = 6 + i, b.eval_return = -3.0 + i;
    b.theta = Eigen::VectorXd::Constant(n, 0.5 + i);
    b.observation_stats = Eigen::VectorXd::Constant(7, 100.0 + i);
    log.write_theta_best(b);
    // The statistics are θ_best's: rewritten with it, in place.
    EXPECT_EQ(read_run(p).theta_best->observation_stats, Eigen::VectorXd::Constant(7, 100.0 + i));
  }
  EXPECT_LT(fs::file_size(p), size_after_first + static_cast<std::uintmax_t>(n) * sizeof(double));
  b.next_iteration = 40;
  log.write_theta_best(b, /*theta_changed=*/false);
  EXPECT_THROW(log.write_vector("theta_best", std::vector<double>{1.0}, "", ""), RunLogError);
  log.close();
  const RunContents c = read_run(p);
  ASSERT_TRUE(c.theta_best.has_value());
  EXPECT_EQ(c.theta_best->iteration, 14);
  EXPECT_EQ(c.theta_best->eval_return, 6.0);
  EXPECT_EQ(c.theta_best->first_iteration, 0);
  EXPECT_EQ(c.theta_best->next_iteration, 40);
  EXPECT_EQ(c.theta_best->theta, Eigen::VectorXd::Constant(n, 9.5));
  EXPECT_EQ(c.theta_best->observation_stats, Eigen::VectorXd::Constant(7, 109.0));
  EXPECT_TRUE(c.vectors.empty());  // nor are the statistics
  // Back to none (a resume from a checkpoint that did not track θ_best) empties it.
  RunLog again = RunLog::open(p, info, OpenMode::kResume);
  // A new θ_best without statistics (normalisation turned off by a forced resume) drops the old ones.
  b.iteration = 30, b.next_iteration = 31, b.eval_return = 50.0, b.observation_stats = Eigen::VectorXd();
  again.write_theta_best(b);
  EXPECT_EQ(read_run(p).theta_best->iteration, 30);
  EXPECT_EQ(read_run(p).theta_best->observation_stats.size(), 0);
  again.write_theta_best(BestTheta{.first_iteration = 20,
                                   .next_iteration = 20,
                                   .iteration = -1,
                                   .eval_return = std::numeric_limits<double>::quiet_NaN(),
                                   .theta = {},
                                   .observation_stats = {}});
  again.close();
  EXPECT_FALSE(read_run(p).theta_best->found());
  EXPECT_EQ(read_run(p).theta_best->observation_stats.size(), 0);
  EXPECT_EQ(read_run(p).theta_best->first_iteration, 20);
}

TEST_F(RunLogTest, MovedLogKeepsWorkingAndClosedLogRefuses) {
  const fs::path p = dir_ / "run.h5";
  RunLog a = RunLog::open(p, make_info(), OpenMode::kCreate);
  a.append(make_record(0));
  RunLog b = std::move(a);
  b.append(make_record(1));
  b.close();
  EXPECT_THROW(b.append(make_record(2)), RunLogError);
  EXPECT_EQ(read_run(p).rows.size(), 2u);
}

TEST_F(RunLogTest, ReadRunWhileTheWriterIsOpenInTheSameProcess) {
  const fs::path p = dir_ / "run.h5";
  RunLog log = RunLog::open(p, make_info(), OpenMode::kCreate);
  for (std::int64_t i = 0; i < 5; ++i) log.append(make_record(i));
  log.flush();
  EXPECT_EQ(read_run(p).rows.size(), 5u);
  log.append(make_record(5));
  EXPECT_EQ(log.rows(), 6);
  log.close();
  EXPECT_EQ(read_run(p).rows.size(), 6u);
}

/// Opens `p` for reading and resuming; both must fail with RunLogFormatError naming the file
/// and print nothing on stderr (no HDF5 error stack).
void expect_clear_format_error(const fs::path& p) {
  ::testing::internal::CaptureStderr();
  std::string read_what, resume_what;
  try {
    read_run(p);
  } catch (const RunLogFormatError& e) {
    read_what = e.what();
  }
  try {
    RunLog::open(p, make_info(), OpenMode::kResume);
  } catch (const RunLogFormatError& e) {
    resume_what = e.what();
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(read_what.find(p.string()), std::string::npos) << "read_run: '" << read_what << "'";
  EXPECT_NE(resume_what.find(p.string()), std::string::npos) << "resume: '" << resume_what << "'";
  EXPECT_EQ(err, "") << "HDF5 printed on stderr";
  std::cout << "  message: " << read_what << "\n";
}

TEST_F(RunLogTest, RandomBytesGiveAClearError) {
  const fs::path p = dir_ / "random.h5";
  std::mt19937 gen(42);
  std::string bytes(4096, '\0');
  for (char& ch : bytes) ch = static_cast<char>(gen() & 0xFF);
  write_bytes(p, bytes);
  expect_clear_format_error(p);
  write_bytes(p, "");
  expect_clear_format_error(p);
}

TEST_F(RunLogTest, TruncatedHdf5FileGivesAClearError) {
  const fs::path p = dir_ / "run.h5";
  write_log(p, 1000);
  const std::string bytes = read_bytes(p);
  ASSERT_GT(bytes.size(), 1000u);
  for (std::size_t keep : {bytes.size() / 2, std::size_t{200}, std::size_t{40}}) {
    const fs::path cut = dir_ / ("cut" + std::to_string(keep) + ".h5");
    write_bytes(cut, bytes.substr(0, keep));
    expect_clear_format_error(cut);
  }
}

TEST_F(RunLogTest, MissingDirectoryGivesErrorNamingThePath) {
  const fs::path p = dir_ / "no" / "such" / "dir" / "run.h5";
  for (OpenMode mode : {OpenMode::kCreate, OpenMode::kOverwrite}) {
    ::testing::internal::CaptureStderr();
    try {
      RunLog::open(p, make_info(), mode);
      ADD_FAILURE() << "created a file in a missing directory";
    } catch (const RunLogError& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("cannot create file"), std::string::npos) << e.what();
      std::cout << "  message: " << e.what() << "\n";
    }
    EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  }
}

TEST_F(RunLogTest, UnwritableDirectoryGivesErrorNamingThePath) {
  // Tests run as root, for whom chmod does not make a directory read-only; /proc and /sys
  // refuse new files even for root.
  for (const fs::path& dir : {fs::path("/proc"), fs::path("/sys")}) {
    if (!fs::is_directory(dir)) continue;
    const fs::path p = dir / "spsarl_run_log_test.h5";
    try {
      RunLog::open(p, make_info(), OpenMode::kOverwrite);
      ADD_FAILURE() << "created " << p;
    } catch (const RunLogError& e) {
      EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(p));
  }
}

TEST_F(RunLogTest, FullDiskGivesErrorNamingThePath) {
  // /dev/full accepts open() and fails every write with ENOSPC, like a full disk.
  const fs::path p = "/dev/full";
  if (!fs::exists(p)) GTEST_SKIP() << "no /dev/full on this system";
  ::testing::internal::CaptureStderr();
  try {
    RunLog log = RunLog::open(p, make_info(), OpenMode::kOverwrite);
    for (int i = 0; i < 1000; ++i) log.append(make_record(i));
    log.close();
    ADD_FAILURE() << "wrote to /dev/full";
  } catch (const RunLogError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    std::cout << "  message: " << e.what() << "\n";
  }
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

// The crash-safety contract: a writer killed with SIGKILL leaves a file that read_run and h5py
// open, holding at least every flushed row.
TEST_F(RunLogTest, SurvivesKill9AfterFlush) {
  const fs::path p = dir_ / "killed.h5";
  constexpr std::int64_t kFlushed = 300;
  constexpr std::int64_t kUnflushed = 2000;  // several chunks: raw data reaches the file
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      RunLog log = RunLog::open(p, make_info(), OpenMode::kCreate);
      log.write_vector("bytes_per_rank", std::vector<double>{1.0, 2.0}, "bytes", "per rank");
      for (std::int64_t i = 0; i < kFlushed; ++i) {
        log.append(make_record(i));
        log.flush();
      }
      log.set_attribute("unflushed_attribute", "x");
      for (std::int64_t i = kFlushed; i < kFlushed + kUnflushed; ++i) log.append(make_record(i));
      std::raise(SIGKILL);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(4);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "child exited with " << WEXITSTATUS(status);
  ASSERT_EQ(WTERMSIG(status), SIGKILL);

  const RunContents c = read_run(p);
  ASSERT_GE(c.rows.size(), static_cast<std::size_t>(kFlushed));
  ASSERT_LE(c.rows.size(), static_cast<std::size_t>(kFlushed + kUnflushed));
  for (std::int64_t i = 0; i < kFlushed; ++i) EXPECT_EQ(c.rows[i], make_record(i)) << "row " << i;
  std::cout << "  rows after kill -9: " << c.rows.size() << " (flushed " << kFlushed << ")\n";
  EXPECT_EQ(c.status, "running");
  EXPECT_EQ(c.vectors.at("bytes_per_rank").size(), 2u);

  // Resuming the killed run works too.
  {
    RunLog log = RunLog::open(p, make_info(), OpenMode::kResume);
    log.truncate(kFlushed);
    log.append(make_record(kFlushed));
    log.set_status("completed", "", kFlushed);
  }
  EXPECT_EQ(read_run(p).rows.size(), static_cast<std::size_t>(kFlushed + 1));
}

TEST_F(RunLogTest, KilledLogOpensInH5py) {
  if (!have_h5py()) GTEST_SKIP() << "needs /usr/bin/python3 with h5py";
  const fs::path p = dir_ / "killed.h5";
  constexpr std::int64_t kFlushed = 100;
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    try {
      RunLog log = RunLog::open(p, make_info(), OpenMode::kCreate);
      for (std::int64_t i = 0; i < kFlushed; ++i) {
        log.append(make_record(i));
        log.flush();
      }
      for (std::int64_t i = kFlushed; i < kFlushed + 700; ++i) log.append(make_record(i));
      std::raise(SIGKILL);
    } catch (...) {
      ::_exit(3);
    }
    ::_exit(4);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status));
  // Plain h5py.File(p, "r"): no SWMR flag, no h5clear needed.
  const char* script = R"(import sys, h5py
n_min = int(sys.argv[2])
with h5py.File(sys.argv[1], "r") as f:
    run = f["runs"]["acrobot_stochastic-all-seed3"]
    it = run["iterations"]
    lengths = {k: it[k].shape[0] for k in it}
    assert len(set(lengths.values())) == 1, lengths
    n = it["iteration"].shape[0]
    assert n >= n_min, n
    cols = {k: it[k][()] for k in it}
    assert list(cols["iteration"][:n_min]) == list(range(n_min))
    print("  h5py rows after kill -9:", n)
)";
  EXPECT_EQ(run_python(dir_, script, p.string() + " " + std::to_string(kFlushed)), 0);
}

TEST_F(RunLogTest, H5pySeesTheDocumentedSchema) {
  if (!have_h5py()) GTEST_SKIP() << "needs /usr/bin/python3 with h5py";
  const fs::path p = dir_ / "run.h5";
  {
    RunLog log = RunLog::open(p, make_info(), OpenMode::kCreate);
    for (std::int64_t i = 0; i < 5; ++i) log.append(make_record(i));
    log.write_theta_final(Eigen::VectorXd::Constant(52, 0.5));
    log.set_attribute("wire_bytes_total", "42");
    log.write_vector("bytes_per_rank", std::vector<double>{1.0, 2.0}, "bytes", "per rank");
    log.write_vector("counts_per_rank", std::vector<std::int64_t>{3, 4}, "bytes", "counts");
    log.set_attribute("a_count", std::int64_t{7});
    SessionInfo resumed = make_info().session;
    resumed.host = "node-2";
    resumed.first_iteration = 3;
    log.add_session(resumed);
    log.set_status("completed", "done", 4);
  }
  const char* script = R"(import sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert f.attrs["spsarl_schema_version"] == 2 and f.attrs["spsarl_schema_version"].dtype == np.int64
assert isinstance(f.attrs["spsarl_version"], str)
assert list(f["runs"].keys()) == ["acrobot_stochastic-all-seed3"], list(f["runs"].keys())
run = f["runs/acrobot_stochastic-all-seed3"]
a = run.attrs
for k in ["name", "config_toml", "config_resolved_toml", "config_hash", "spsarl_version", "method",
          "variant", "status", "status_message", "spsarl_git_commit", "spsarl_git_describe",
          "build_type", "compiler", "command_line", "host", "start_time_utc"]:
    assert isinstance(a[k], str), (k, type(a[k]))
assert a["ranks"] == 4 and a["ranks"].dtype == np.int64
assert a["a_count"] == 7 and a["a_count"].dtype == np.int64
assert a["host"] == "node-1" and a["command_line"] == "spsarl train --config 'a b.toml' --out r.h5"
s = run["sessions"]
assert [h.decode() for h in s["host"][()]] == ["node-1", "node-2"], s["host"][()]
assert list(s["first_iteration"][()]) == [0, 3] and s["first_iteration"].dtype == np.int64
assert list(s["ranks"][()]) == [4, 4] and s["ranks"].dtype == np.int64
# Every dataset says what it holds.
def described(name, obj):
    if isinstance(obj, h5py.Dataset):
        assert isinstance(obj.attrs.get("units"), str), ("units", name)
        assert obj.attrs.get("description"), ("description", name)
run.visititems(described)
assert run["iterations/wall_time"].attrs["units"] == "seconds"
assert run["counts_per_rank"].dtype == np.int64
assert a["name"] == "acrobot_stochastic-all-seed3"
assert a["seed"] == 0xFFFFFFFFFFFFFFF3 and a["seed"].dtype == np.uint64
assert a["status"] == "completed" and a["status_message"] == "done"
assert a["status_iteration"] == 4 and a["status_iteration"].dtype == np.int64
assert a["wire_bytes_total"] == "42"
assert "\u03b8" in a["config_toml"]
assert dict(run["config"].attrs) == {"env.name": "acrobot", "spsa.a": "0.1",
    "esn.reservoir": "100", "a.first_alphabetically": "x"}, dict(run["config"].attrs)
assert set(run.keys()) == {"config", "iterations", "theta_layout", "theta_initial",
                           "theta_final", "bytes_per_rank", "counts_per_rank", "sessions"}, set(run.keys())
lay = run["theta_layout"]
assert set(lay.keys()) == {"names", "offsets", "rows", "cols"}
assert [s.decode() for s in lay["names"][()]] == ["W_s", "W_h", "W_a"]
assert list(lay["offsets"][()]) == [0, 24, 40] and lay["offsets"].dtype == np.int64
assert list(lay["rows"][()]) == [4, 4, 3] and list(lay["cols"][()]) == [6, 4, 4]
for name in ["theta_initial", "theta_final"]:
    assert run[name].dtype == np.float64 and run[name].shape == (52,), name
assert list(run["bytes_per_rank"][()]) == [1.0, 2.0]
it = run["iterations"]
types = {"iteration": np.int64, "l_k": np.float64, "c_k": np.float64, "f_plus": np.float64,
         "f_minus": np.float64, "eval_return": np.float64, "eval_steps": np.int64,
         "episode_steps": np.int64, "wall_time": np.float64, "active_block": np.int32,
         "gradient_norm": np.float64}
assert set(it.keys()) == set(types), set(it.keys())
for k, t in types.items():
    d = it[k]
    assert d.dtype == t, (k, d.dtype)
    assert d.shape == (5,) and d.maxshape == (None,) and d.chunks == (256,), (k, d.shape, d.chunks)
assert list(it["iteration"][()]) == [0, 1, 2, 3, 4]
assert list(it["active_block"][()]) == [-1, 0, 1, 2, -1]
assert it["episode_steps"][4] == 10000000004
)";
  EXPECT_EQ(run_python(dir_, script, p.string()), 0);
}

// A schema v1 log (written before provenance, resolved TOML and int64 counts) is still read:
// made here from a v2 log the way v1 differed (h5py), then read back.
TEST_F(RunLogTest, ReadsSchemaVersion1Logs) {
  if (!have_h5py()) GTEST_SKIP() << "needs /usr/bin/python3 with h5py";
  const fs::path p = dir_ / "v1.h5";
  {
    RunLog log = RunLog::open(p, make_info(), OpenMode::kCreate);
    for (std::int64_t i = 0; i < 3; ++i) log.append(make_record(i));
    log.write_vector("wire_bytes_sent_per_rank", std::vector<std::int64_t>{10, 20}, "bytes", "sent");
    log.set_attribute("mpi_ranks", std::int64_t{2});
    log.set_status("completed", "", 3);
  }
  const char* script = R"(import sys, h5py, numpy as np
with h5py.File(sys.argv[1], "r+") as f:
    f.attrs["spsarl_schema_version"] = np.int64(1)
    run = f["runs/acrobot_stochastic-all-seed3"]
    for k in ["config_resolved_toml", "spsarl_git_commit", "spsarl_git_describe", "build_type",
              "compiler", "command_line", "host", "start_time_utc", "ranks"]:
        del run.attrs[k]
    del run["sessions"]
    run.attrs["mpi_ranks"] = np.float64(2)
    v = run["wire_bytes_sent_per_rank"][()].astype(np.float64)
    del run["wire_bytes_sent_per_rank"]
    run["wire_bytes_sent_per_rank"] = v
    def strip(name, obj):
        if isinstance(obj, h5py.Dataset):
            for a in ("units", "description"):
                if a in obj.attrs:
                    del obj.attrs[a]
    run.visititems(strip)
)";
  ASSERT_EQ(run_python(dir_, script, p.string()), 0);
  const RunContents c = read_run(p);
  EXPECT_EQ(c.rows.size(), 3u);
  EXPECT_TRUE(c.info.config_resolved_toml.empty());
  EXPECT_TRUE(c.sessions.empty());
  EXPECT_EQ(c.info.session.ranks, 0);
  EXPECT_EQ(c.number_attributes.at("mpi_ranks"), 2.0);
  EXPECT_FALSE(c.integer_attributes.contains("mpi_ranks"));
  EXPECT_EQ(c.vectors.at("wire_bytes_sent_per_rank"), (std::vector<double>{10.0, 20.0}));
  EXPECT_EQ(read_run_info(p).resolved, make_info().resolved);
  // A version this build does not know is refused by name.
  ASSERT_EQ(
      run_python(
          dir_,
          "import sys, h5py, numpy as np\nh5py.File(sys.argv[1], 'r+').attrs['spsarl_schema_version'] = np.int64(3)\n",
          p.string()),
      0);
  EXPECT_THROW(
      {
        try {
          (void)read_run(p);
        } catch (const RunLogFormatError& e) {
          EXPECT_NE(std::string(e.what()).find("schema version 3 is not supported"), std::string::npos) << e.what();
          throw;
        }
      },
      RunLogFormatError);
}

// Not a pass/fail test: measures the cost of the trainer's append + flush per iteration.
TEST_F(RunLogTest, MeasuresCostOfFlushedAppend) {
  const fs::path p = dir_ / "timing.h5";
  RunLog log = RunLog::open(p, make_info(), OpenMode::kCreate);
  constexpr int kRows = 3000;
  auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < kRows; ++i) log.append(make_record(i));
  auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < kRows; ++i) {
    log.append(make_record(i));
    log.flush();
  }
  auto t2 = std::chrono::steady_clock::now();
  const double append_us = std::chrono::duration<double, std::micro>(t1 - t0).count() / kRows;
  const double flushed_us = std::chrono::duration<double, std::micro>(t2 - t1).count() / kRows;
  std::cout << "  append: " << append_us << " us/row, append+flush: " << flushed_us << " us/row\n";
  RecordProperty("append_us", std::to_string(append_us));
  RecordProperty("append_flush_us", std::to_string(flushed_us));
  EXPECT_LT(flushed_us, 20'000.0);  // only catches a pathological regression
}

}  // namespace
}  // namespace spsarl::io
