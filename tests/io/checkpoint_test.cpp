// Checkpoint files: bit-exact round trip, atomic replace with one .prev, and a clear
// CheckpointError for every way a file can be bad.
#include "spsarl/checkpoint/checkpoint.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <span>

#include "spsarl/core/hash.hpp"

namespace spsarl::io {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class CheckpointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("spsarl-ckpt-test-" + std::to_string(::getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static Checkpoint sample(std::int64_t k = 17) {
    Checkpoint c;
    c.spsarl_version = "0.1.0";
    c.name = "mcc-all-seed3";
    c.config_toml = "[run]\nname = \"mcc\"\n# odd text: \"quotes\" \\ and\nnew lines\n\n";
    c.config_overrides = {"spsa.c=0.2", "run.seed=3"};
    c.config_hash = "0123456789abcdef";
    c.resolved = {{"run.name", "\"mcc\""}, {"spsa.c", "0.2"}, {"empty", ""}};
    c.seed = 0xfedcba9876543210ULL;
    c.method = "spsa";
    c.variant = "all";
    c.next_iteration = k;
    Eigen::VectorXd theta(9);
    theta << 0.1, -0.0, std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::denorm_min(),
        std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(), 1.0 / 3.0,
        std::numeric_limits<double>::infinity(), std::bit_cast<double>(0x000fffffffffffffULL);
    c.state["theta"] = theta;
    c.state["empty"] = Eigen::VectorXd(0);
    c.log_rows = k;
    c.theta_hash = 42;
    return c;
  }

  static std::string read(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void write(const fs::path& p, const std::string& s) {
    std::ofstream out(p, std::ios::binary | std::ios::trunc);
    out << s;
  }
  // load_checkpoint must throw CheckpointError whose message contains `needle`.
  static void expect_error(const fs::path& p, const std::string& needle) {
    try {
      (void)load_checkpoint(p);
      ADD_FAILURE() << "no error for " << p;
    } catch (const CheckpointError& e) {
      EXPECT_THAT(e.what(), HasSubstr(needle));
      EXPECT_THAT(e.what(), HasSubstr(p.string()));
    }
  }

  fs::path dir_;
};

// The header of the current format (fixed-width numbers, as save_checkpoint writes it).
std::string fmt_header(std::uint64_t payload_bytes, std::uint64_t checksum, std::uint64_t archive_bytes) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "spsarl-checkpoint\nformat_version %u\npayload_bytes %020ju\npayload_fnv1a64 "
                "%016jx\narchive_bytes %020ju\n\n",
                kCheckpointFormatVersion, static_cast<std::uintmax_t>(payload_bytes),
                static_cast<std::uintmax_t>(checksum), static_cast<std::uintmax_t>(archive_bytes));
  return buf;
}

void expect_bit_equal(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  ASSERT_EQ(a.size(), b.size());
  for (Eigen::Index i = 0; i < a.size(); ++i)
    EXPECT_EQ(std::bit_cast<std::uint64_t>(a[i]), std::bit_cast<std::uint64_t>(b[i])) << "element " << i;
}

TEST_F(CheckpointTest, RoundTripIsBitExact) {
  const Checkpoint c = sample();
  save_checkpoint(dir_ / "c.ckpt", c);
  const Checkpoint r = load_checkpoint(dir_ / "c.ckpt");
  EXPECT_EQ(r.format_version, kCheckpointFormatVersion);
  EXPECT_EQ(r.spsarl_version, c.spsarl_version);
  EXPECT_EQ(r.name, c.name);
  EXPECT_EQ(r.config_toml, c.config_toml);
  EXPECT_EQ(r.config_overrides, c.config_overrides);
  EXPECT_EQ(r.config_hash, c.config_hash);
  EXPECT_EQ(r.resolved, c.resolved);
  EXPECT_EQ(r.seed, c.seed);
  EXPECT_EQ(r.method, c.method);
  EXPECT_EQ(r.variant, c.variant);
  EXPECT_EQ(r.next_iteration, c.next_iteration);
  EXPECT_EQ(r.log_rows, c.log_rows);
  EXPECT_EQ(r.theta_hash, c.theta_hash);
  EXPECT_GT(r.saved_unix_time, 0);
  ASSERT_EQ(r.state.size(), c.state.size());
  for (const auto& [name, v] : c.state) expect_bit_equal(r.state.at(name), v);
  EXPECT_FALSE(fs::exists(dir_ / "c.ckpt.tmp"));
}

TEST_F(CheckpointTest, RandomVectorsRoundTripBitExact) {
  std::mt19937_64 gen(7);
  Checkpoint c = sample();
  Eigen::VectorXd v(4000);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    double x = 0.0;
    do x = std::bit_cast<double>(gen());  // every finite bit pattern, all exponents
    while (std::isnan(x));
    v[i] = x;
  }
  c.state["theta"] = v;
  save_checkpoint(dir_ / "c.ckpt", c);
  expect_bit_equal(load_checkpoint(dir_ / "c.ckpt").state.at("theta"), v);
}

TEST_F(CheckpointTest, ReplaceKeepsOnePrevious) {
  const fs::path p = dir_ / "c.ckpt";
  save_checkpoint(p, sample(1));
  EXPECT_FALSE(fs::exists(dir_ / "c.ckpt.prev"));
  save_checkpoint(p, sample(2));
  save_checkpoint(p, sample(3));
  EXPECT_EQ(load_checkpoint(p).next_iteration, 3);
  EXPECT_EQ(load_checkpoint(dir_ / "c.ckpt.prev").next_iteration, 2);
  EXPECT_FALSE(fs::exists(dir_ / "c.ckpt.tmp"));
}

TEST_F(CheckpointTest, FailedSaveLeavesPreviousCheckpointIntact) {
  const fs::path p = dir_ / "c.ckpt";
  save_checkpoint(p, sample(5));
  const std::string before = read(p);
  fs::create_directory(dir_ / "c.ckpt.tmp");  // the temporary cannot be created
  EXPECT_THROW(save_checkpoint(p, sample(6)), CheckpointError);
  EXPECT_EQ(read(p), before);
  EXPECT_FALSE(fs::exists(dir_ / "c.ckpt.prev"));
}

TEST_F(CheckpointTest, RefusesToReplaceNonRegularFile) {
  fs::create_directory(dir_ / "d");
  try {
    save_checkpoint(dir_ / "d", sample());
    ADD_FAILURE() << "saved over a directory";
  } catch (const CheckpointError& e) {
    EXPECT_THAT(e.what(), HasSubstr("not a regular file"));
  }
  if (fs::exists("/dev/full")) {
    EXPECT_THROW(save_checkpoint("/dev/full", sample()), CheckpointError);
    EXPECT_TRUE(fs::is_character_file("/dev/full"));
  }
}

TEST_F(CheckpointTest, MissingDirectoryIsAnError) {
  try {
    save_checkpoint(dir_ / "no" / "such" / "c.ckpt", sample());
    ADD_FAILURE();
  } catch (const CheckpointError& e) {
    EXPECT_THAT(e.what(), HasSubstr("No such file or directory"));
  }
}

TEST_F(CheckpointTest, SymlinkedTemporaryIsReplacedNotFollowed) {
  // A symbolic link at `c.ckpt.tmp` (here to /dev/full, which fails every write with ENOSPC) is
  // removed and the temporary created new: the file it points to is never written. (The message of
  // a full disk is checked on a real full tmpfs: CTest mishap.disk_full_at_any_point.)
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  fs::create_symlink("/dev/full", dir_ / "c.ckpt.tmp");
  const fs::path victim = dir_ / "victim";
  { std::ofstream(victim) << "precious"; }
  fs::create_symlink(victim, dir_ / "d.ckpt.tmp");
  save_checkpoint(dir_ / "c.ckpt", sample());
  save_checkpoint(dir_ / "d.ckpt", sample());
  EXPECT_EQ(load_checkpoint(dir_ / "c.ckpt").next_iteration, sample().next_iteration);
  EXPECT_TRUE(fs::is_regular_file(fs::symlink_status(dir_ / "d.ckpt")));
  std::ifstream in(victim);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "precious");
  EXPECT_FALSE(fs::exists(fs::symlink_status(dir_ / "c.ckpt.tmp")));
}

TEST_F(CheckpointTest, MissingFile) { expect_error(dir_ / "absent.ckpt", "no such file"); }

TEST_F(CheckpointTest, DirectoryIsNotACheckpoint) {
  fs::create_directory(dir_ / "d.ckpt");
  expect_error(dir_ / "d.ckpt", "is a directory");
}

TEST_F(CheckpointTest, UnreadableFile) {
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any file";
  save_checkpoint(dir_ / "c.ckpt", sample());
  fs::permissions(dir_ / "c.ckpt", fs::perms::none);
  expect_error(dir_ / "c.ckpt", "cannot open");
}

TEST_F(CheckpointTest, EmptyFile) {
  write(dir_ / "c.ckpt", "");
  expect_error(dir_ / "c.ckpt", "empty file");
}

TEST_F(CheckpointTest, TruncatedAtEveryLength) {
  save_checkpoint(dir_ / "c.ckpt", sample());
  const std::string full = read(dir_ / "c.ckpt");
  for (std::size_t n = 1; n < full.size(); n += (n < 200 ? 1 : 37)) {
    write(dir_ / "t.ckpt", full.substr(0, n));
    EXPECT_THROW((void)load_checkpoint(dir_ / "t.ckpt"), CheckpointError) << "length " << n;
  }
  write(dir_ / "t.ckpt", full.substr(0, full.size() - 10));
  expect_error(dir_ / "t.ckpt", "truncated checkpoint: payload has");
}

TEST_F(CheckpointTest, FlippedBytesAreDetected) {
  save_checkpoint(dir_ / "c.ckpt", sample());
  const std::string full = read(dir_ / "c.ckpt");
  const std::size_t payload = full.find("\n\n") + 2;
  for (std::size_t i = 0; i < full.size(); i += 7) {
    std::string bad = full;
    bad[i] = static_cast<char>(bad[i] ^ 0x01);  // e.g. '1' -> '0': still parses as a number
    write(dir_ / "b.ckpt", bad);
    EXPECT_THROW((void)load_checkpoint(dir_ / "b.ckpt"), CheckpointError) << "byte " << i;
  }
  std::string bad = full;
  bad[payload + 40] = static_cast<char>(bad[payload + 40] ^ 0x01);
  write(dir_ / "b.ckpt", bad);
  expect_error(dir_ / "b.ckpt", "corrupted checkpoint: payload checksum");
}

TEST_F(CheckpointTest, RandomBytes) {
  std::mt19937 gen(3);
  std::string junk(4096, '\0');
  for (char& ch : junk) ch = static_cast<char>(gen());
  write(dir_ / "r.ckpt", junk);
  expect_error(dir_ / "r.ckpt", "not an spsarl checkpoint");
}

TEST_F(CheckpointTest, WrongMagic) {
  save_checkpoint(dir_ / "c.ckpt", sample());
  std::string full = read(dir_ / "c.ckpt");
  full.replace(0, 6, "SPSARL");
  write(dir_ / "c.ckpt", full);
  expect_error(dir_ / "c.ckpt", "wrong magic");
}

TEST_F(CheckpointTest, NewerFormatVersionIsRefused) {
  save_checkpoint(dir_ / "c.ckpt", sample());
  std::string full = read(dir_ / "c.ckpt");
  const std::string from = "format_version " + std::to_string(kCheckpointFormatVersion) + "\n";
  full.replace(full.find(from), from.size(), "format_version 99\n");
  write(dir_ / "c.ckpt", full);
  expect_error(dir_ / "c.ckpt", "written by a newer spsarl: format 99 > " + std::to_string(kCheckpointFormatVersion));
}

// The payload is the archive, then each state vector's doubles in name order, then θ_best's and its
// observation statistics', raw.
TEST_F(CheckpointTest, Format4StoresTheValuesRawAfterTheArchive) {
  Checkpoint c = sample();
  c.state["theta"] = Eigen::VectorXd::Random(1000);
  c.best = BestTheta{.first_iteration = 0,
                     .next_iteration = 17,
                     .iteration = 5,
                     .eval_return = -12.5,
                     .theta = Eigen::VectorXd::Random(1000),
                     .observation_stats = Eigen::VectorXd::Random(23)};
  save_checkpoint(dir_ / "c.ckpt", c);
  const std::string full = read(dir_ / "c.ckpt");
  EXPECT_THAT(full, HasSubstr("\nformat_version 4\n"));
  const std::size_t payload = full.find("\n\n") + 2;
  const std::size_t at = full.find("archive_bytes ");
  ASSERT_NE(at, std::string::npos);
  const std::size_t archive = std::stoull(full.substr(at + 14, 20));
  // "empty" sorts before "theta": no bytes, then theta's 8000, θ_best's 8000 and the statistics' 184.
  ASSERT_EQ(full.size(), payload + archive + 2 * 8 * 1000 + 8 * 23);
  EXPECT_EQ(std::memcmp(full.data() + payload + archive, c.state["theta"].data(), 8 * 1000), 0);
  EXPECT_EQ(std::memcmp(full.data() + payload + archive + 8 * 1000, c.best->theta.data(), 8 * 1000), 0);
  EXPECT_EQ(std::memcmp(full.data() + payload + archive + 16 * 1000, c.best->observation_stats.data(), 8 * 23), 0);
  const Checkpoint r = load_checkpoint(dir_ / "c.ckpt");
  expect_bit_equal(r.state.at("theta"), c.state["theta"]);
  ASSERT_TRUE(r.best.has_value());
  expect_bit_equal(r.best->theta, c.best->theta);
  expect_bit_equal(r.best->observation_stats, c.best->observation_stats);
}

// θ_best's record round-trips bit for bit (a NaN return of "none yet" and -0.0 included); a
// checkpoint without one (as an older format loads) stays without.
TEST_F(CheckpointTest, BestThetaRoundTripsBitExact) {
  for (const BestTheta& b : {BestTheta{.first_iteration = 3,
                            .next_iteration = 17,
                            .iteration = 16,
                            .eval_return = -0.0,
                            .theta = Eigen::VectorXd::LinSpaced(9, -1.0, 1.0),
                            .observation_stats = Eigen::VectorXd::LinSpaced(7, -0.0, 3.0)},
                             BestTheta{.first_iteration = 17,
                             .next_iteration = 17,
                             .iteration = -1,
                             .eval_return = std::bit_cast<double>(0x7ff8dead0000beefULL),
                             .theta = Eigen::VectorXd::Zero(9),
                             .observation_stats = {}},
                             BestTheta{.first_iteration = 0,
                             .next_iteration = 17,
                             .iteration = 0,
                             .eval_return = -std::numeric_limits<double>::infinity(),
                             .theta = Eigen::VectorXd(0),
                             .observation_stats = Eigen::VectorXd::Constant(3, 2.5)}}) {
    Checkpoint c = sample();
    c.best = b;
    save_checkpoint(dir_ / "c.ckpt", c);
    const Checkpoint r = load_checkpoint(dir_ / "c.ckpt");
    ASSERT_TRUE(r.best.has_value());
    EXPECT_EQ(r.best->first_iteration, b.first_iteration);
    EXPECT_EQ(r.best->next_iteration, b.next_iteration);
    EXPECT_EQ(r.best->iteration, b.iteration);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(r.best->eval_return), std::bit_cast<std::uint64_t>(b.eval_return));
    expect_bit_equal(r.best->theta, b.theta);
    expect_bit_equal(r.best->observation_stats, b.observation_stats);
    expect_bit_equal(r.state.at("theta"), c.state.at("theta"));
  }
  save_checkpoint(dir_ / "none.ckpt", sample());
  EXPECT_FALSE(load_checkpoint(dir_ / "none.ckpt").best.has_value());
}

// Rewrites a file's header for `payload` (keeping its archive length): a file whose
// checksum is right but whose contents are not, as a hand edit could make.
std::string restamped(const std::string& full, const std::string& payload) {
  const std::size_t at = full.find("archive_bytes ");
  const std::uint64_t archive = std::stoull(full.substr(at + 14, 20));
  return fmt_header(payload.size(), fnv1a64(payload), archive) + payload;
}

TEST_F(CheckpointTest, ValueBytesMustMatchTheVectorLengths) {
  save_checkpoint(dir_ / "c.ckpt", sample());
  const std::string full = read(dir_ / "c.ckpt");
  const std::string payload = full.substr(full.find("\n\n") + 2);
  write(dir_ / "long.ckpt", restamped(full, payload + std::string(8, '\0')));
  expect_error(dir_ / "long.ckpt", "the vectors hold 72 bytes of values, the payload 80");
  write(dir_ / "short.ckpt", restamped(full, payload.substr(0, payload.size() - 8)));
  expect_error(dir_ / "short.ckpt", "vector length 9 exceeds the 8 values the payload holds");
}

TEST_F(CheckpointTest, ArchiveLongerThanThePayloadIsRefused) {
  save_checkpoint(dir_ / "c.ckpt", sample());
  std::string full = read(dir_ / "c.ckpt");
  const std::size_t at = full.find("archive_bytes ") + 14;
  full.replace(at, 20, "99999999999999999999");
  write(dir_ / "c.ckpt", full);
  expect_error(dir_ / "c.ckpt", "bad archive_bytes line");
}

// Checkpoints written before format 2 must still resume.
TEST_F(CheckpointTest, Format1FileStillLoads) {
  const fs::path v1 = fs::path(SPSARL_TEST_DATA_DIR) / "checkpoint-format1.ckpt";
  const Checkpoint c = load_checkpoint(v1);
  EXPECT_EQ(c.format_version, 1u);
  EXPECT_EQ(c.name, "app_small-all-seed5");
  EXPECT_EQ(c.next_iteration, 3);
  const Eigen::VectorXd& theta = c.state.at("theta");
  EXPECT_EQ(theta.size(), 3 * 2 + 3 * 3 + 2 * 3);  // 3 units: W_s 3x2, W_h 3x3, W_a 2x3
  // The hash the run stored of θ: the values decoded are the bits it had.
  EXPECT_EQ(Fnv1a64{}
                .add(std::as_bytes(std::span<const double>(theta.data(), static_cast<std::size_t>(theta.size()))))
                .value(),
            c.theta_hash);
  EXPECT_FALSE(c.best.has_value());  // format 1 did not track θ_best
  // Saved again, it becomes the current format with the same contents.
  save_checkpoint(dir_ / "v3.ckpt", c);
  const Checkpoint again = load_checkpoint(dir_ / "v3.ckpt");
  EXPECT_EQ(again.format_version, kCheckpointFormatVersion);
  EXPECT_EQ(again.config_toml, c.config_toml);
  EXPECT_EQ(again.saved_unix_time, c.saved_unix_time);
  ASSERT_EQ(again.state.size(), c.state.size());
  for (const auto& [name, v] : c.state) expect_bit_equal(again.state.at(name), v);
}

// Format 2 (θ as raw doubles, no θ_best record) still loads, without a θ_best: the run resumes
// tracking it from the checkpoint's iteration (run/run_setup.hpp, resume_best).
TEST_F(CheckpointTest, Format2FileStillLoadsWithoutBestTheta) {
  const Checkpoint c = load_checkpoint(fs::path(SPSARL_TEST_DATA_DIR) / "checkpoint-format2.ckpt");
  EXPECT_EQ(c.format_version, 2u);
  EXPECT_EQ(c.name, "app_small-all-seed5");
  EXPECT_EQ(c.next_iteration, 3);
  EXPECT_FALSE(c.best.has_value());
  const Eigen::VectorXd& theta = c.state.at("theta");
  EXPECT_EQ(theta.size(), 3 * 2 + 3 * 3 + 2 * 3);
  EXPECT_EQ(Fnv1a64{}
                .add(std::as_bytes(std::span<const double>(theta.data(), static_cast<std::size_t>(theta.size()))))
                .value(),
            c.theta_hash);
  save_checkpoint(dir_ / "v3.ckpt", c);
  const Checkpoint again = load_checkpoint(dir_ / "v3.ckpt");
  EXPECT_EQ(again.format_version, kCheckpointFormatVersion);
  EXPECT_FALSE(again.best.has_value());
  expect_bit_equal(again.state.at("theta"), theta);
}

TEST_F(CheckpointTest, Format1CorruptionIsStillDetected) {
  const std::string v1 = read(fs::path(SPSARL_TEST_DATA_DIR) / "checkpoint-format1.ckpt");
  std::string bad = v1;
  bad[bad.size() - 30] = static_cast<char>(bad[bad.size() - 30] ^ 0x01);
  write(dir_ / "bad.ckpt", bad);
  expect_error(dir_ / "bad.ckpt", "corrupted checkpoint: payload checksum");
  write(dir_ / "short.ckpt", v1.substr(0, v1.size() - 5));
  expect_error(dir_ / "short.ckpt", "truncated checkpoint: payload has");
}

TEST_F(CheckpointTest, WriteTimeAndSizeOf40UnitEsn) {
  // The 40-unit ESN on Acrobot (positions: 4 inputs, 3 actions): W_s 40x4, W_h 40x40, W_a 3x40.
  Checkpoint c = sample();
  Eigen::VectorXd theta = Eigen::VectorXd::Random(40 * 4 + 40 * 40 + 3 * 40);
  c.state["theta"] = theta;
  const fs::path p = dir_ / "c.ckpt";
  const int n = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) save_checkpoint(p, c);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count() / n;
  const auto t1 = std::chrono::steady_clock::now();
  for (int i = 0; i < n; ++i) (void)load_checkpoint(p);
  const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count() / n;
  std::printf("checkpoint of %lld parameters: %ju bytes, save %.3f ms (with fsync), load %.3f ms\n",
              static_cast<long long>(theta.size()), static_cast<std::uintmax_t>(fs::file_size(p)), ms, load_ms);
  RecordProperty("bytes", static_cast<int>(fs::file_size(p)));
  expect_bit_equal(load_checkpoint(p).state.at("theta"), theta);
}

}  // namespace
}  // namespace spsarl::io
