// Training checkpoints: the complete resumable state of a run (next iteration + named state
// vectors + the config it was started with), written atomically and verified on load.
// Boost.Serialization stays behind src/checkpoint/: nothing in this header needs Boost.
//
// clang-format off
// ## Checkpoint file format, version 4
//
// A header of `key value` lines, one empty line, then the payload.
//
//     spsarl-checkpoint                                <- magic line, exactly this
//     format_version 4
//     payload_bytes 00000000000000012345               <- byte length of the payload (20 digits)
//     payload_fnv1a64 0123456789abcdef                 <- FNV-1a 64 of the payload bytes (hex)
//     archive_bytes 00000000000000002345               <- how many of them are the archive (20 digits)
//                                                      <- empty line
//     22 serialization::archive 19 ...                 <- the archive: a boost::archive::text_oarchive
//     <raw doubles>                                    <- the state vectors' values, then θ_best's,
//                                                         then its statistics
//
// The archive (portable; it records the Boost archive version) holds the Checkpoint fields in
// declaration order, each state vector as its name and length only, then the θ_best record (a
// 0/1 flag; with 1: first_iteration, next_iteration, iteration, eval_return's bit pattern as a
// uint64, θ_best's length, the length of its observation statistics). The values follow it:
// each state vector in name order, then θ_best (empty until an iteration had a non-NaN return),
// then BestTheta::observation_stats (empty without observation normalisation), as IEEE-754 little-endian doubles, so every value (-0.0,
// denormals, inf, NaN payloads) round-trips bit for bit. They are streamed from and into the
// vectors in chunks: a checkpoint of d parameters is 8d bytes plus the archive and needs no
// second copy of θ in memory (format 1 wrote up to 21 digits per value into an in-memory text,
// 357 MiB and 18 s at d = 25M). The numbers in the header have fixed widths because the header
// is written twice, before the payload and, with its length and checksum, over it afterwards.
// The header's length and checksum detect truncation and corruption that would still parse; the
// format version is checked before the payload is touched, so a file of a newer spsarl is
// refused by name.
//
// Format 3 (read, no longer written) is format 4 without the statistics' length and values: it
// loads with empty observation_stats. Format 2 (read too) is format 3 without the θ_best record
// and values; format 1
// (read too) had no archive_bytes line and variable-width numbers, and its payload was one text
// archive with each value's bit pattern as a decimal integer inside it. A checkpoint of format 1
// or 2 loads with `best` empty: the run resumes tracking θ_best from its next iteration
// (BestTheta::first_iteration).
//
// ## Atomic replace
//
// save_checkpoint writes `PATH.tmp` and fsyncs it, makes `PATH.prev` a hard link to the current
// `PATH` (one previous checkpoint is kept), renames `PATH.tmp` over `PATH` (atomic) and fsyncs
// the directory. Once a first checkpoint exists, `PATH` is at every instant a complete
// checkpoint, across kill -9 and (thanks to the fsyncs) power loss. On a filesystem without hard
// links `PATH` is renamed to `PATH.prev` instead, and briefly absent. Paths that exist but are not regular files (e.g. /dev/full) are refused, never replaced.
// clang-format on
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "spsarl/core/best_theta.hpp"
#include "spsarl/core/run_identity.hpp"

namespace spsarl::io {

/// The format version this spsarl writes; load_checkpoint refuses newer ones.
inline constexpr std::uint32_t kCheckpointFormatVersion = 4;

/// Everything needed to resume a run bit-identically, plus what identifies the run (the
/// RunIdentity its log holds too; here spsarl_version is the version that wrote the file).
struct Checkpoint : RunIdentity {
  std::uint32_t format_version = kCheckpointFormatVersion;
  std::int64_t next_iteration = 0;               ///< the first iteration still to run
  std::map<std::string, Eigen::VectorXd> state;  ///< Algorithm::state() after next_iteration-1
  std::int64_t log_rows = 0;                     ///< rows of the run log when saved (= next_iteration; kept to check)
  std::uint64_t theta_hash = 0;                  ///< train::theta_hash of state["theta"], if present (diagnostic)
  std::int64_t saved_unix_time = 0;              ///< seconds since the epoch at save (diagnostic)
  /// θ_best after next_iteration-1 (format 3); empty when read from format 1 or 2, which did not
  /// track it. Written as an empty record when empty.
  std::optional<BestTheta> best;
};

/// Any checkpoint failure. The message names the file and what is wrong with it.
class CheckpointError : public std::runtime_error {
 public:
  CheckpointError(const std::filesystem::path& path, const std::string& what);
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }

 private:
  std::filesystem::path path_;
};

/// Writes `c` to `path` atomically (see "Atomic replace" above). Throws CheckpointError; on
/// failure the previous checkpoint at `path` is untouched.
void save_checkpoint(const std::filesystem::path& path, const Checkpoint& c);

/// Reads and verifies a checkpoint. Throws CheckpointError when the file is missing or
/// unreadable, is not a checkpoint (wrong magic, random bytes), is truncated or corrupted
/// (length or checksum mismatch, unparsable payload), or was written by a newer spsarl.
Checkpoint load_checkpoint(const std::filesystem::path& path);

/// The checks and decoding of load_checkpoint on a checkpoint's bytes already in memory (the
/// fuzz target's entry point); `path` only names the source in messages.
Checkpoint parse_checkpoint(std::string_view bytes, const std::filesystem::path& path);

/// `path` + suffix, e.g. sibling(p, ".prev"): the names save_checkpoint uses beside `path`.
std::filesystem::path checkpoint_sibling(const std::filesystem::path& path, const char* suffix);

}  // namespace spsarl::io
