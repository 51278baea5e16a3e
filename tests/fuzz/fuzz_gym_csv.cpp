// libFuzzer target: the gym-reference CSV reader and replayer (check::check_directory,
// i.e. `spsarl gym-check DIR`).
//
// Input: the first line is the trajectory file's name (it selects the environment: acrobot.csv,
// CartPole-v1.csv, ...; a name that is not a safe `*.csv` file name becomes traj.csv, chosen by
// column counts); then the trajectory CSV. A line `=== episodes.csv ===` starts an optional
// episode index. The files are written to a private temporary directory, because the reader
// takes a directory. check_directory never throws: every problem must come back in its report.
#include <unistd.h>

#include <cstddef>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "spsarl/check/reference_check.hpp"

namespace {
namespace fs = std::filesystem;
constexpr std::string_view kIndexMarker = "\n=== episodes.csv ===\n";

const fs::path& work_dir() {
  static const fs::path dir = [] {
    std::string tmpl = (fs::temp_directory_path() / "spsarl-fuzz-gym-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) std::abort();
    return fs::path(tmpl);
  }();
  return dir;
}

std::string safe_name(std::string_view name) {
  if (name.size() < 5 || name.size() > 64 || !name.ends_with(".csv") || name == "episodes.csv")
    return "traj.csv";
  for (const char ch : name) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                    ch == '_' || ch == '-' || ch == '.';
    if (!ok || name.starts_with(".")) return "traj.csv";
  }
  return std::string(name);
}

void write(const fs::path& p, std::string_view text) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out) std::abort();  // the harness, not the reader, failed
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view in(reinterpret_cast<const char*>(data), size);
  const std::size_t nl = in.find('\n');
  const std::string name = safe_name(in.substr(0, nl));
  in = nl == std::string_view::npos ? std::string_view{} : in.substr(nl + 1);
  const std::size_t m = in.find(kIndexMarker);

  const fs::path& dir = work_dir();
  for (const auto& entry : fs::directory_iterator(dir)) fs::remove(entry.path());
  write(dir / name, in.substr(0, m == std::string_view::npos ? in.size() : m + 1));
  if (m != std::string_view::npos) write(dir / "episodes.csv", in.substr(m + kIndexMarker.size()));

  const spsarl::check::DirectoryReport report = spsarl::check::check_directory(dir);
  if (std::getenv("SPSARL_FUZZ_VERBOSE") != nullptr) {
    for (const std::string& e : report.errors) std::fprintf(stderr, "%s\n", e.c_str());
    for (const auto& f : report.files)
      std::fprintf(stderr, "%s: %s, %d episodes, %ld mismatches\n", f.file.c_str(), f.env_id.c_str(), f.episodes,
                   f.mismatch_count);
  }
  return 0;
}
