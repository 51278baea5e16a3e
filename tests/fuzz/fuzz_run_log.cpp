// libFuzzer target: the HDF5 run-log reader behind `spsarl train --resume`: io::read_run, then
// RunLog::open(kResume) + truncate + set_status on the same file, as a resume does.
//
// The input is the file's bytes, written to a private temporary file (HDF5 reads files). The
// reader must succeed or throw RunLogError; anything else is a bug. libhdf5 is not
// instrumented: ASan still catches its heap errors through the allocator, but coverage
// guidance comes from our code only.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "spsarl/runlog/run_log.hpp"

namespace {
namespace fs = std::filesystem;

const fs::path& log_path() {
  static const fs::path path = [] {
    std::string tmpl = (fs::temp_directory_path() / "spsarl-fuzz-log-XXXXXX").string();
    if (::mkdtemp(tmpl.data()) == nullptr) std::abort();
    return fs::path(tmpl) / "run.h5";
  }();
  return path;
}
}  // namespace

// SPSARL_FUZZ_VERBOSE=1 prints each refused input's message (to read a regression run).
static bool verbose() {
  static const bool v = std::getenv("SPSARL_FUZZ_VERBOSE") != nullptr;
  return v;
}

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // A previous crashed run may leave no lock behind, but an flock on tmpfs is pointless anyway.
  ::setenv("HDF5_USE_FILE_LOCKING", "FALSE", 1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path& path = log_path();
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) std::abort();  // the harness, not the reader, failed
  }
  try {
    const spsarl::io::RunContents run = spsarl::io::read_run(path);
    spsarl::io::RunInfo info;
    info.name = run.info.name;
    spsarl::io::RunLog log = spsarl::io::RunLog::open(path, info, spsarl::io::OpenMode::kResume);
    log.truncate(log.rows() / 2);
    log.set_status("running", "resumed by the fuzzer", log.rows());
    log.close();
  } catch (const spsarl::io::RunLogError& e) {
    if (verbose()) std::fprintf(stderr, "%s\n", e.what());
  }
  return 0;
}
