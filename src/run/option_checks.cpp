// Checks of a run's options before anything is read or written: seeds in range, options that
// contradict each other or would be ignored, and output paths the filesystem cannot hold.
#include <fmt/format.h>

#include <charconv>
#include <climits>
#include <stdexcept>

#include "run_setup.hpp"
#include "same_file.hpp"
#include "spsarl/checkpoint/checkpoint.hpp"

namespace spsarl::run {

std::uint64_t parse_seed(std::string_view option, std::string_view text) {
  // CLI11 prefixes its own option name ("--seed: ..."); others pass theirs.
  const std::string who = option.empty() ? std::string() : fmt::format("{}: ", option);
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || text.find_first_not_of("0123456789") != std::string_view::npos || ptr != end)
    throw std::invalid_argument(fmt::format("{}'{}' is not a seed (a whole number 0 .. {})", who, text, kMaxSeed));
  // run.seed is a TOML integer, which is signed 64-bit: a larger seed could not be recorded.
  if (ec == std::errc::result_out_of_range || v > kMaxSeed)
    throw std::invalid_argument(
        fmt::format("{}{} is out of range: a seed is 0 .. {} (2^63-1, the largest TOML integer run.seed can hold)", who,
                    text, kMaxSeed));
  return v;
}

namespace {

// The key an override assigns ("run.seed" of "run.seed=3").
std::string assigned_key(const std::string& assignment) {
  std::string key = assignment.substr(0, assignment.find('='));
  const auto first = key.find_first_not_of(" \t"), last = key.find_last_not_of(" \t");
  return first == std::string::npos ? std::string() : key.substr(first, last - first + 1);
}

std::string shortened(const std::string& s) {
  return s.size() <= 48 ? s : s.substr(0, 40) + "..." + s.substr(s.size() - 8);
}

}  // namespace

void check_train_options(const TrainOptions& o) {
  if (o.resume && o.overwrite)
    throw std::invalid_argument(
        "--resume and --overwrite contradict each other: --resume continues the log at --out, "
        "--overwrite replaces it; pass one of them");
  if (o.force && !o.resume)
    throw std::invalid_argument(
        "--force only applies with --resume (it accepts a changed config); to replace an "
        "existing log, pass --overwrite");
  for (const std::string& s : o.sets) {
    const std::string key = assigned_key(s);
    if (o.seed && key == "run.seed")
      throw std::invalid_argument(
          fmt::format("--seed {} and --set {} both set run.seed: pass one of them", *o.seed, s));
    if (o.variant && key == "spsa.variant")
      throw std::invalid_argument(
          fmt::format("--variant {} and --set {} both set spsa.variant: pass one of them", *o.variant, s));
    if (o.method && key == "run.method")
      throw std::invalid_argument(
          fmt::format("--method {} and --set {} both set run.method: pass one of them", *o.method, s));
  }
  // The tag becomes part of the run name and so of sweep log file names: portable characters only.
  if (o.tag.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-.") != std::string::npos)
    throw std::invalid_argument(
        fmt::format("--tag {}: may contain only letters, digits, '_', '-' and '.'", shortened(o.tag)));
  if (o.config.empty()) return;
  // With --overwrite the config would be replaced by the log it describes; without, the
  // message would only say the file exists.
  if (!o.out.empty() && detail::same_file(o.out, o.config))
    throw std::invalid_argument(fmt::format("--out {} is the config file --config {}: choose another output path",
                                            o.out.string(), o.config.string()));
  if (!o.checkpoint.empty() && detail::same_file(o.checkpoint, o.config))
    throw std::invalid_argument(fmt::format("--checkpoint {} is the config file --config {}: choose another path",
                                            o.checkpoint.string(), o.config.string()));
}

namespace detail {

void check_path_length(const std::filesystem::path& p, const std::string& what) {
  for (const auto& part : p) {
    const std::string name = part.string();
    if (name.size() > NAME_MAX)
      throw std::invalid_argument(fmt::format(
          "{} {}: the file name '{}' is {} bytes, longer than the {} a file name may have (NAME_MAX); choose a "
          "shorter name",
          what, shortened(p.string()), shortened(name), name.size(), NAME_MAX));
  }
  std::error_code ec;
  const auto abs = std::filesystem::absolute(p, ec);
  const std::size_t length = ec ? p.string().size() : abs.string().size();
  if (length >= PATH_MAX)
    throw std::invalid_argument(
        fmt::format("{} {}: the path is {} bytes, longer than the {} a path may have "
                    "(PATH_MAX); choose a shorter path",
                    what, shortened(p.string()), length, PATH_MAX - 1));
}

void check_output_path_lengths(const std::filesystem::path& out, const std::filesystem::path& checkpoint,
                               const std::string& what) {
  check_path_length(out, what);
  // The checkpoint's siblings are written only at the first checkpoint; refuse now, not then.
  for (const char* suffix : {"", ".tmp", ".prev"})
    check_path_length(io::checkpoint_sibling(checkpoint, suffix), "checkpoint");
}

}  // namespace detail
}  // namespace spsarl::run
