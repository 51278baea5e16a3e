// --grid: axes of config values a sweep runs the Cartesian product of, and how a grid point
// becomes part of a run name (and so of a log's file name).
#include <fmt/format.h>

#include <set>
#include <stdexcept>

#include "spsarl/run/sweep.hpp"

namespace spsarl::run {
namespace {

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t"), last = s.find_last_not_of(" \t");
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

// Splits on commas outside [...] and quotes, so an array or a string value may hold commas.
std::vector<std::string> split_values(const std::string& text) {
  std::vector<std::string> out(1);
  int depth = 0;
  char quote = 0;
  for (const char ch : text) {
    if (quote != 0) {
      if (ch == quote) quote = 0;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '[') {
      ++depth;
    } else if (ch == ']') {
      --depth;
    } else if (ch == ',' && depth == 0) {
      out.emplace_back();
      continue;
    }
    out.back() += ch;
  }
  for (auto& v : out) v = trimmed(v);
  return out;
}

GridAxis parse_axis(const std::string& option) {
  const std::size_t eq = option.find('=');
  const std::string key = trimmed(option.substr(0, eq));
  if (eq == std::string::npos || key.empty())
    throw std::invalid_argument(
        fmt::format("--grid {}: expected section.key=value1,value2,...", option));
  GridAxis axis{key, {}};
  if (trimmed(option.substr(eq + 1)).empty())
    throw std::invalid_argument(
        fmt::format("--grid {}: no values; list at least one after '='", option));
  std::set<std::string> seen;
  for (const std::string& v : split_values(option.substr(eq + 1))) {
    if (v.empty())
      throw std::invalid_argument(fmt::format("--grid {}: an empty value in the list", option));
    if (!seen.insert(v).second)
      throw std::invalid_argument(
          fmt::format("--grid {}: the value {} is listed twice", option, v));
    axis.values.push_back(v);
  }
  return axis;
}

// The key an override assigns ("spsa.c" of "spsa.c=0.2").
std::string set_key(const std::string& assignment) {
  return trimmed(assignment.substr(0, assignment.find('=')));
}

}  // namespace

std::vector<GridAxis> parse_grids(const SweepOptions& o) {
  std::vector<GridAxis> axes;
  for (const std::string& g : o.grids) {
    GridAxis axis = parse_axis(g);
    for (const GridAxis& earlier : axes)
      if (earlier.key == axis.key)
        throw std::invalid_argument(
            fmt::format("--grid {} is given twice; list all its values in one --grid {}=v1,v2,...",
                        axis.key, axis.key));
    if (axis.key == "run.seed")
      throw std::invalid_argument(
          fmt::format("--grid {}: a sweep sets run.seed from --seeds; use --seeds", g));
    if (axis.key == "spsa.variant" && !o.variants.empty())
      throw std::invalid_argument(
          fmt::format("--grid {} and --variants both set spsa.variant: pass one of them", g));
    for (const std::string& s : o.sets)
      if (set_key(s) == axis.key)
        throw std::invalid_argument(
            fmt::format("--grid {} and --set {} both set {}: pass one of them", g, s, axis.key));
    axes.push_back(std::move(axis));
  }
  return axes;
}

std::string encode_grid_item(const std::string& key, const std::string& value) {
  std::string out;
  for (const char ch : key + "=" + value) {
    const auto u = static_cast<unsigned char>(ch);
    if ((u >= 'a' && u <= 'z') || (u >= 'A' && u <= 'Z') || (u >= '0' && u <= '9') || ch == '.')
      out += ch;
    else if (ch == '_')
      out += "__";
    else if (ch == '=')
      out += "_e";
    else if (ch == '-')
      out += "_m";
    else if (ch == '+')
      out += "_p";
    else
      out += fmt::format("_x{:02x}", u);
  }
  return out;
}

std::string grid_tag(const GridPoint& point) {
  std::string tag;
  for (const auto& [key, value] : point) {
    if (!tag.empty()) tag += '-';
    tag += encode_grid_item(key, value);
  }
  return tag;
}

}  // namespace spsarl::run
