// Start-up checks of a run: config, output paths, identity, resume consistency.
#include "run_setup.hpp"

#include <fmt/format.h>

#include <stdexcept>

#include "spsarl/run/config_from_log.hpp"
#include "spsarl/version.hpp"

namespace spsarl::run::detail {

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : sep) + x;
  return s;
}

ResumeSource load_resume_source(const std::filesystem::path& path) {
  try {
    return ResumeSource{path, io::load_checkpoint(path)};
  } catch (const io::CheckpointError& e) {
    // The previous checkpoint is kept for exactly this case.
    const auto prev = io::checkpoint_sibling(path, ".prev");
    if (std::filesystem::is_regular_file(prev))
      throw std::runtime_error(
          fmt::format("{} (the previous checkpoint may still be good: --resume {})", e.what(), prev.string()));
    throw;
  }
}

config::Config resolve_config(const TrainOptions& o, const std::vector<std::string>& overrides,
                              const std::vector<std::string>& names, const std::optional<ResumeSource>& resume) {
  if (!o.config.empty() && is_run_log(o.config)) return config_from_log(o.config, o.run, overrides, names);
  if (o.run)
    throw std::runtime_error(fmt::format("--run {} needs --config to be a run log (an HDF5 file){}", *o.run,
                                         o.config.empty() ? "" : fmt::format("; {} is not one", o.config.string())));
  if (!o.config.empty()) return config::load_config(o.config, overrides, names);
  if (!resume) throw std::runtime_error("--config is required (it may be omitted only with --resume)");
  std::vector<std::string> all = resume->checkpoint.config_overrides;
  std::vector<std::string> all_names;
  for (const auto& a : all) all_names.push_back("the checkpoint's recorded --set " + a);
  all.insert(all.end(), overrides.begin(), overrides.end());
  all_names.insert(all_names.end(), names.begin(), names.end());
  return config::parse_config(resume->checkpoint.config_toml, "config of checkpoint " + resume->path.string(), all,
                              all_names);
}

namespace {

// An existing path we are about to write must be a regular file: never a device or directory.
void require_regular_or_absent(const std::filesystem::path& p, const char* what) {
  std::error_code ec;
  const auto st = std::filesystem::status(p, ec);
  if (st.type() != std::filesystem::file_type::not_found && st.type() != std::filesystem::file_type::regular &&
      !ec)
    throw std::runtime_error(fmt::format("{} {} exists and is not a regular file", what, p.string()));
  const auto dir = p.parent_path().empty() ? std::filesystem::path(".") : p.parent_path();
  if (!std::filesystem::is_directory(dir, ec))
    throw std::runtime_error(fmt::format("{} {}: directory {} does not exist", what, p.string(), dir.string()));
}

}  // namespace

void check_output_paths(const std::filesystem::path& out, const std::filesystem::path& checkpoint) {
  require_regular_or_absent(out, "output");
  require_regular_or_absent(checkpoint, "checkpoint");
  // A checkpoint written over the log (or over the log's .tmp/.prev siblings) would destroy it.
  // A path weakly_canonical cannot resolve is compared as written (made absolute), never as the
  // empty path an error returns, which would make any two such paths "equal".
  const auto canon = [](const std::filesystem::path& p) {
    std::error_code ec;
    auto c = std::filesystem::weakly_canonical(p, ec);
    return ec ? std::filesystem::absolute(p, ec).lexically_normal() : c;
  };
  const auto log = canon(out);
  for (const auto& c : {checkpoint, io::checkpoint_sibling(checkpoint, ".tmp"), io::checkpoint_sibling(checkpoint, ".prev")})
    if (canon(c) == log)
      throw std::runtime_error(fmt::format("--checkpoint {} would overwrite the log {}: choose another path",
                                           checkpoint.string(), out.string()));
}

std::string run_name(const config::Config& c, const std::string& tag) {
  const std::string_view kind = c.run.method == config::Method::kSpsa ? optim::to_string(c.spsa.variant)
                                                                     : config::to_string(c.run.method);
  return fmt::format("{}-{}{}-seed{}", c.run.name, kind, tag.empty() ? "" : "-" + tag, c.run.seed);
}

io::RunIdentity make_identity(const config::Config& c, const std::string& tag) {
  io::RunIdentity id;
  id.name = run_name(c, tag);
  id.spsarl_version = kVersion;
  id.config_toml = c.source_text;
  id.config_overrides = c.overrides;
  id.config_hash = c.hash();
  id.resolved = c.resolved();
  id.seed = c.run.seed;
  id.method = config::to_string(c.run.method);
  id.variant = c.run.method == config::Method::kSpsa ? optim::to_string(c.spsa.variant) : "";
  return id;
}

std::vector<std::string> apply_resume(const ResumeSource& resume, bool force, io::RunIdentity& identity,
                                      train::Algorithm& algorithm) {
  const io::Checkpoint& c = resume.checkpoint;
  const std::string path = resume.path.string();
  // The run's identity is never forceable: a checkpoint of another run is refused outright.
  if (c.name != identity.name || c.seed != identity.seed || c.method != identity.method ||
      c.variant != identity.variant)
    throw std::runtime_error(fmt::format(
        "checkpoint {} belongs to another run: '{}' (seed {}, method {}, variant {}), not '{}' (seed {}, method "
        "{}, variant {})",
        path, c.name, c.seed, c.method, c.variant, identity.name, identity.seed, identity.method, identity.variant));
  // The log's config_hash is written once, at creation. Later checkpoints carry that hash, so a
  // resume that changed resume-free keys (or one forced with --force) can itself be resumed.
  identity.config_hash = c.config_hash;
  std::vector<std::string> forced = config::diff_resolved(c.resolved, identity.resolved, config::kResumeFreeKeys);
  if (!forced.empty() && !force)
    throw std::runtime_error(fmt::format("the config differs from the one checkpoint {} was written with: {}; "
                                         "pass --force to resume with the new values",
                                         path, join(forced, "; ")));
  if (c.log_rows != c.next_iteration)
    throw std::runtime_error(fmt::format("checkpoint {} is inconsistent: next iteration {} but {} log rows", path,
                                         c.next_iteration, c.log_rows));
  try {
    algorithm.restore(c.next_iteration, c.state);
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("checkpoint {} does not fit this config: {}", path, e.what()));
  }
  return forced;
}

io::BestTheta resume_best(ResumeSource& resume, Eigen::Index dim) {
  const io::Checkpoint& c = resume.checkpoint;
  if (!c.best) {
    io::BestTheta none;
    none.first_iteration = none.next_iteration = c.next_iteration;
    return none;
  }
  io::BestTheta& b = *resume.checkpoint.best;
  const bool fits = b.first_iteration >= 0 && b.first_iteration <= b.next_iteration &&
                    b.next_iteration == c.next_iteration && b.iteration < b.next_iteration &&
                    (!b.found() || b.iteration >= b.first_iteration) &&
                    (!b.found() || b.theta.size() == dim);
  if (!fits)
    throw std::runtime_error(
        fmt::format("checkpoint {} is inconsistent: θ_best of iteration {} among iterations {} .. "
                    "{} with {} parameters, for a checkpoint of iteration {} with {}",
                    resume.path.string(), b.iteration, b.first_iteration, b.next_iteration - 1,
                    b.theta.size(), c.next_iteration, dim));
  return std::move(b);
}

}  // namespace spsarl::run::detail
