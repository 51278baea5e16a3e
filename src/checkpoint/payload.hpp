// The checkpoint payload codecs (private to src/checkpoint): the Boost text archive of the
// fields, in format 1 with the state vectors inside it and in formats 2 and 3 with only their
// lengths (the values follow the archive as raw little-endian doubles, streamed, see
// checkpoint.hpp); format 3 adds the θ_best record.
#pragma once

#include <cstdint>
#include <string>

#include "spsarl/checkpoint/checkpoint.hpp"

namespace spsarl::io::detail {

/// The archive (format kCheckpointFormatVersion) of `c` with saved_unix_time =
/// `saved_unix_time`; each state vector, and θ_best, appears as its length only.
std::string encode_archive(const Checkpoint& c, std::int64_t saved_unix_time);

/// Decodes a format-1 payload (the vectors' values inside the archive). Throws std::exception.
Checkpoint decode_payload_v1(const std::string& payload);

/// Decodes a format-2 or format-3 archive: every field, and each state vector (and θ_best)
/// allocated at its length with its values still to be read (at most `value_bytes` / 8 entries
/// in all, else it throws).
Checkpoint decode_archive(const std::string& archive, std::uint64_t value_bytes);

}  // namespace spsarl::io::detail
