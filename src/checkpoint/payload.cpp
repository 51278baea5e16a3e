// The checkpoint payload codecs: Boost text archives of the Checkpoint fields in declaration
// order. Format 1 holds the state vectors' bit patterns as decimal integers inside the archive;
// formats 2 to 4 hold only their lengths, the values following the archive as raw bytes;
// format 3 appends the θ_best record, and format 4 its observation statistics' length.
#include "payload.hpp"

#include <fmt/format.h>

#include <bit>
#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <sstream>
#include <stdexcept>
#include <string_view>

namespace spsarl::io::detail {
namespace {

// Upper bound on any element count or string length read from an archive: the bytes left in
// it. A length that a checksum-valid but hand-edited file could hold must never drive a huge
// allocation.
struct Reader {
  boost::archive::text_iarchive& ar;
  std::istream& is;  // the archive's stream
  std::size_t size;  // of the archive

  std::uint64_t left() {
    const auto at = static_cast<std::streamoff>(is.tellg());
    return at < 0 || static_cast<std::uint64_t>(at) > size ? 0 : size - static_cast<std::uint64_t>(at);
  }
  std::uint64_t count() {
    std::uint64_t n = 0;
    ar >> n;
    if (n > left()) throw std::runtime_error(fmt::format("element count {} exceeds the payload size", n));
    return n;
  }
  // Boost's string loader resizes the string to the length it reads before reading a byte, so
  // a corrupted length would allocate up to 2^64 bytes: strings are read here instead, in
  // Boost's layout (length, one space, the bytes), with the length checked first.
  std::string string() {
    std::uint64_t n = 0;
    ar >> n;
    if (n > left()) throw std::runtime_error(fmt::format("string length {} exceeds the payload size", n));
    is.get();  // the separating space
    std::string s(n, '\0');
    is.read(s.data(), static_cast<std::streamsize>(n));
    if (static_cast<std::uint64_t>(is.gcount()) != n) throw std::runtime_error("string runs past the payload");
    return s;
  }
  // Format 1: the values' bit patterns, one archive integer each.
  Eigen::VectorXd vector() {
    const std::uint64_t n = count();
    Eigen::VectorXd v(static_cast<Eigen::Index>(n));
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      std::uint64_t bits = 0;
      ar >> bits;
      v[i] = std::bit_cast<double>(bits);
    }
    return v;
  }
};

// What a Boost text archive starts with: its signature, as a length-prefixed string.
constexpr std::string_view kArchiveSignature = "22 serialization::archive ";

// The θ_best record: a 0/1 flag, then (with 1) its numbers and θ_best as `vector` reads it, and
// from format 4 on its observation statistics the same way.
template <class ReadVector>
std::optional<BestTheta> best_record(Reader& r, std::uint32_t format, ReadVector&& vector) {
  std::uint32_t present = 0;
  r.ar >> present;
  if (present > 1) throw std::runtime_error(fmt::format("θ_best flag {} is not 0 or 1", present));
  if (present == 0) return std::nullopt;
  BestTheta b;
  std::uint64_t bits = 0;
  r.ar >> b.first_iteration >> b.next_iteration >> b.iteration >> bits;
  b.eval_return = std::bit_cast<double>(bits);
  b.theta = vector(r);
  if (format >= 4) b.observation_stats = vector(r);
  return b;
}

// The fields of every format; `vector` reads one state vector (format 1: its values; formats 2
// to 4: its length).
template <class ReadVector>
Checkpoint decode_fields(const std::string& archive, ReadVector&& vector) {
  // Boost's archive constructor reads that string with its unchecked loader (see Reader), so
  // anything else must be refused before an archive is made.
  if (!archive.starts_with(kArchiveSignature)) throw std::runtime_error("not a Boost text archive (no signature)");
  std::istringstream is(archive);
  boost::archive::text_iarchive ar(is);
  Reader r{ar, is, archive.size()};
  Checkpoint c;
  ar >> c.format_version;
  c.spsarl_version = r.string();
  c.name = r.string();
  c.config_toml = r.string();
  for (std::uint64_t i = 0, n = r.count(); i < n; ++i) c.config_overrides.push_back(r.string());
  c.config_hash = r.string();
  for (std::uint64_t i = 0, n = r.count(); i < n; ++i) {
    std::string k = r.string();
    c.resolved.emplace_back(std::move(k), r.string());
  }
  ar >> c.seed;
  c.method = r.string();
  c.variant = r.string();
  ar >> c.next_iteration;
  for (std::uint64_t i = 0, n = r.count(); i < n; ++i) {
    std::string name = r.string();
    c.state[name] = vector(r);
  }
  ar >> c.log_rows >> c.theta_hash >> c.saved_unix_time;
  if (c.format_version >= 3) c.best = best_record(r, c.format_version, vector);
  return c;
}

}  // namespace

// Field order is the format: append new fields at the end and bump kCheckpointFormatVersion.
std::string encode_archive(const Checkpoint& c, std::int64_t saved_unix_time) {
  std::ostringstream os;
  {
    boost::archive::text_oarchive ar(os);
    auto put_string = [&](const std::string& s) { ar << s; };
    const std::uint32_t version = kCheckpointFormatVersion;
    ar << version;
    put_string(c.spsarl_version);
    put_string(c.name);
    put_string(c.config_toml);
    const auto n_over = static_cast<std::uint64_t>(c.config_overrides.size());
    ar << n_over;
    for (const auto& s : c.config_overrides) put_string(s);
    put_string(c.config_hash);
    const auto n_res = static_cast<std::uint64_t>(c.resolved.size());
    ar << n_res;
    for (const auto& [k, v] : c.resolved) {
      put_string(k);
      put_string(v);
    }
    ar << c.seed;
    put_string(c.method);
    put_string(c.variant);
    ar << c.next_iteration;
    const auto n_state = static_cast<std::uint64_t>(c.state.size());
    ar << n_state;
    for (const auto& [name, v] : c.state) {
      put_string(name);
      const auto n = static_cast<std::uint64_t>(v.size());
      ar << n;  // the values follow the archive (save_checkpoint streams them)
    }
    ar << c.log_rows << c.theta_hash << saved_unix_time;
    const std::uint32_t present = c.best ? 1 : 0;
    ar << present;
    if (c.best) {
      const BestTheta& b = *c.best;
      const auto bits = std::bit_cast<std::uint64_t>(b.eval_return);  // NaN and -0.0 exactly
      const auto n = static_cast<std::uint64_t>(b.theta.size());
      const auto n_stats = static_cast<std::uint64_t>(b.observation_stats.size());
      ar << b.first_iteration << b.next_iteration << b.iteration << bits << n << n_stats;  // values follow
    }
  }  // the archive writes its trailer on destruction
  return os.str();
}

Checkpoint decode_payload_v1(const std::string& payload) {
  return decode_fields(payload, [](Reader& r) { return r.vector(); });
}

Checkpoint decode_archive(const std::string& archive, std::uint64_t value_bytes) {
  std::uint64_t entries_left = value_bytes / sizeof(double);
  return decode_fields(archive, [&](Reader& r) {
    std::uint64_t n = 0;
    r.ar >> n;
    if (n > entries_left)
      throw std::runtime_error(
          fmt::format("vector length {} exceeds the {} values the payload holds", n, entries_left));
    entries_left -= n;
    return Eigen::VectorXd(static_cast<Eigen::Index>(n));
  });
}

}  // namespace spsarl::io::detail
