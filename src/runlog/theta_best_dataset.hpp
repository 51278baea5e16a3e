// Private to the run log: /runs/<name>/theta_best, θ_best and its attributes (schema in
// experiments/analysis/LOG_SCHEMA.md), written in place and read back.
#pragma once

#include <hdf5.h>

#include <filesystem>
#include <functional>
#include <optional>

#include "spsarl/core/best_theta.hpp"

namespace spsarl::io::detail {

/// Writes `best` as dataset `theta_best` of `run` with its attributes; `flush` writes the file.
/// The values are written only if `theta_changed` (or the dataset is new or of another length;
/// then the file is flushed first, so the new values never land in space the file on disk still
/// assigns to another dataset).
/// An existing dataset of the same length is overwritten in place: HDF5 writes values at once
/// but metadata only at a flush, so its best_iteration is first set to -1 and flushed, and a
/// kill while the values are rewritten leaves a log that says "no θ_best", never new values
/// under the old attributes. Ends with a flush.
void write_theta_best(hid_t run, const BestTheta& best, bool theta_changed, const std::function<void()>& flush,
                      const std::filesystem::path& path);

/// The `theta_best` of `run`; empty if the log has none (written before spsarl tracked it).
std::optional<BestTheta> read_theta_best(hid_t run, const std::filesystem::path& path);

}  // namespace spsarl::io::detail
