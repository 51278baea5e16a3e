// libFuzzer target: the checkpoint reader (io::parse_checkpoint, behind load_checkpoint).
//
// An input that starts with the magic line is parsed as a whole checkpoint file, which
// exercises the header checks. Any other input is taken as a payload and given a valid header
// (its true length and FNV-1a), so the fuzzer reaches the Boost archive decoder behind the
// checksum, as a hand-edited or maliciously crafted file would. The reader must return a
// Checkpoint or throw CheckpointError; anything else is a bug.
#include <fmt/format.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "spsarl/checkpoint/checkpoint.hpp"
#include "spsarl/core/hash.hpp"

// SPSARL_FUZZ_VERBOSE=1 prints each refused input's message (to read a regression run).
static bool verbose() {
  static const bool v = std::getenv("SPSARL_FUZZ_VERBOSE") != nullptr;
  return v;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view in(reinterpret_cast<const char*>(data), size);
  std::string file;
  if (in.starts_with("spsarl-checkpoint\n")) {
    file.assign(in);
  } else {
    const std::string payload(in);
    file = fmt::format("spsarl-checkpoint\nformat_version 1\npayload_bytes {}\npayload_fnv1a64 {:016x}\n\n",
                       payload.size(), spsarl::fnv1a64(payload)) +
           payload;
  }
  try {
    const spsarl::io::Checkpoint c = spsarl::io::parse_checkpoint(file, "fuzz.ckpt");
    (void)c;
  } catch (const spsarl::io::CheckpointError& e) {
    if (verbose()) std::fprintf(stderr, "%s\n", e.what());
  }
  return 0;
}
