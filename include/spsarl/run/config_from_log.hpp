// Rebuilding a run's config from its run log, so a log alone is enough to run it again
// (`spsarl train --config RUN.h5`) or to evaluate its policy.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "spsarl/config/config.hpp"

namespace spsarl::run {

/// The config of the run logged at `path`, exactly as it was in force: parsed from the log's
/// `config_resolved_toml` attribute, or, for a log written before it existed, from the
/// `config/` group's key=value attributes. `run_name`, if given, must be the log's run (else an
/// error naming both). `overrides` (with `override_names`, as for config::parse_config) apply
/// on top. The Config's original_text is the log's `config_toml`, so a run re-created from it
/// logs the same text. Throws io::RunLogError (not a log, damaged, ...) or config::ConfigError.
config::Config config_from_log(const std::filesystem::path& path, const std::optional<std::string>& run_name = {},
                               const std::vector<std::string>& overrides = {},
                               const std::vector<std::string>& override_names = {});

/// Whether `path` is a regular file with the HDF5 signature: `--config` then names a run log.
bool is_run_log(const std::filesystem::path& path);

}  // namespace spsarl::run
