#pragma once
// Whether two paths name one file: the same inode when both exist (hard links, bind mounts),
// otherwise the same weakly canonical path (a file not created yet, reached through symlinks or
// "..").  A path that cannot be resolved names no other file.
#include <filesystem>
#include <system_error>

namespace spsarl::run::detail {

inline bool same_file(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::equivalent(a, b, ec)) return true;
  const auto ca = std::filesystem::weakly_canonical(a, ec);
  if (ec) return false;
  const auto cb = std::filesystem::weakly_canonical(b, ec);
  return !ec && ca == cb;
}

}  // namespace spsarl::run::detail
