// Checkpoint save/load: the header (magic, format version, length, FNV-1a), the Boost text
// archive payload, and the atomic write-fsync-rename sequence. Format documented in
// include/spsarl/io/checkpoint.hpp.
#include "spsarl/io/checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <boost/archive/archive_exception.hpp>
#include <boost/archive/text_iarchive.hpp>
#include <boost/archive/text_oarchive.hpp>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "spsarl/core/hash.hpp"

namespace spsarl::io {

CheckpointError::CheckpointError(const std::filesystem::path& path, const std::string& what)
    : std::runtime_error("checkpoint " + path.string() + ": " + what), path_(path) {}

namespace {

constexpr std::string_view kMagic = "spsarl-checkpoint";

// Upper bound on any element count or string length read from a payload: the bytes left in
// it. A length that a checksum-valid but hand-edited file could hold must never drive a huge
// allocation.
struct Reader {
  boost::archive::text_iarchive& ar;
  std::istream& is;  // the archive's stream
  std::size_t size;  // of the payload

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

// Field order is the format: append new fields at the end and bump kCheckpointFormatVersion.
std::string encode_payload(const Checkpoint& c) {
  std::ostringstream os;
  {
    boost::archive::text_oarchive ar(os);
    auto put_string = [&](const std::string& s) { ar << s; };
    auto put_vector = [&](const Eigen::VectorXd& v) {
      const auto n = static_cast<std::uint64_t>(v.size());
      ar << n;
      // The bit pattern, not the decimal value: exact for -0.0, denormals, inf and NaN.
      for (Eigen::Index i = 0; i < v.size(); ++i) {
        const auto bits = std::bit_cast<std::uint64_t>(v[i]);
        ar << bits;
      }
    };
    ar << c.format_version;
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
      put_vector(v);
    }
    ar << c.log_rows << c.theta_hash << c.saved_unix_time;
  }  // the archive writes its trailer on destruction
  return os.str();
}

// What a Boost text archive starts with: its signature, as a length-prefixed string.
constexpr std::string_view kArchiveSignature = "22 serialization::archive ";

Checkpoint decode_payload(const std::string& payload) {
  // Boost's archive constructor reads that string with its unchecked loader (see Reader), so
  // anything else must be refused before an archive is made.
  if (!payload.starts_with(kArchiveSignature)) throw std::runtime_error("not a Boost text archive (no signature)");
  std::istringstream is(payload);
  boost::archive::text_iarchive ar(is);
  Reader r{ar, is, payload.size()};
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
    c.state[name] = r.vector();
  }
  ar >> c.log_rows >> c.theta_hash >> c.saved_unix_time;
  return c;
}

std::string errno_text(int e) { return std::strerror(e); }

// Writes all of `data` to a new file and fsyncs it: ENOSPC and EIO surface here, not later.
void write_file_synced(const std::filesystem::path& path, const std::string& data) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw CheckpointError(path, "cannot create file: " + errno_text(errno));
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      throw CheckpointError(path, "cannot write: " + errno_text(e));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw CheckpointError(path, "cannot fsync: " + errno_text(e));
  }
  if (::close(fd) != 0) throw CheckpointError(path, "cannot close: " + errno_text(errno));
}

void fsync_directory(const std::filesystem::path& dir) {
  const int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) throw CheckpointError(dir, "cannot open directory to fsync: " + errno_text(errno));
  const int rc = ::fsync(fd);
  const int e = errno;
  ::close(fd);
  // Some filesystems do not support fsync on directories; the renames are still done.
  if (rc != 0 && e != EINVAL && e != ENOTSUP) throw CheckpointError(dir, "cannot fsync directory: " + errno_text(e));
}

// A device or directory at one of our names must never be renamed over (as root, renaming onto
// /dev/full would replace the device node).
void require_regular_or_absent(const std::filesystem::path& p) {
  std::error_code ec;
  const auto st = std::filesystem::symlink_status(p, ec);
  if (ec || st.type() == std::filesystem::file_type::not_found) return;
  if (st.type() != std::filesystem::file_type::regular && st.type() != std::filesystem::file_type::symlink)
    throw CheckpointError(p, "exists and is not a regular file; refusing to replace it");
}

// Splits one header line "key value" off `text` at `pos`; false if there is no complete line.
bool next_line(const std::string& text, std::size_t& pos, std::string_view& line) {
  const std::size_t end = text.find('\n', pos);
  if (end == std::string::npos) return false;
  line = std::string_view(text).substr(pos, end - pos);
  pos = end + 1;
  return true;
}

template <typename T>
bool header_value(std::string_view line, std::string_view key, T& value, int base = 10) {
  if (line.size() <= key.size() + 1 || line.substr(0, key.size()) != key || line[key.size()] != ' ') return false;
  const std::string_view v = line.substr(key.size() + 1);
  const auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), value, base);
  return ec == std::errc{} && p == v.data() + v.size();
}

}  // namespace

std::filesystem::path checkpoint_sibling(const std::filesystem::path& path, const char* suffix) {
  std::filesystem::path p = path;
  p += suffix;
  return p;
}

void save_checkpoint(const std::filesystem::path& path, const Checkpoint& c) {
  const auto tmp = checkpoint_sibling(path, ".tmp");
  const auto prev = checkpoint_sibling(path, ".prev");
  for (const auto& p : {path, tmp, prev}) require_regular_or_absent(p);

  Checkpoint stamped = c;
  stamped.format_version = kCheckpointFormatVersion;
  if (stamped.saved_unix_time == 0)
    stamped.saved_unix_time = std::chrono::duration_cast<std::chrono::seconds>(
                                  std::chrono::system_clock::now().time_since_epoch()).count();
  std::string payload;
  try {
    payload = encode_payload(stamped);
  } catch (const std::exception& e) {
    throw CheckpointError(path, std::string("cannot serialize: ") + e.what());
  }
  const std::string file = fmt::format("{}\nformat_version {}\npayload_bytes {}\npayload_fnv1a64 {:016x}\n\n{}", kMagic,
                                       kCheckpointFormatVersion, payload.size(), spsarl::fnv1a64(payload), payload);
  try {
    write_file_synced(tmp, file);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);  // a partial .tmp is garbage; PATH is untouched
    throw;
  }
  // PATH.prev becomes a second name of the current PATH (a hard link), then rename(2) replaces
  // PATH atomically: PATH never goes missing, even if we are killed between the two steps.
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    if (::unlink(prev.c_str()) != 0 && errno != ENOENT)
      throw CheckpointError(prev, "cannot remove the old previous checkpoint: " + errno_text(errno));
    if (::link(path.c_str(), prev.c_str()) != 0) {
      // No hard links on this filesystem: fall back to a rename (PATH is briefly absent).
      if (::rename(path.c_str(), prev.c_str()) != 0)
        throw CheckpointError(path, "cannot keep the previous checkpoint as " + prev.string() + ": " + errno_text(errno));
    }
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0)
    throw CheckpointError(path, "cannot rename " + tmp.string() + " into place: " + errno_text(errno));
  fsync_directory(path.parent_path());
}

Checkpoint load_checkpoint(const std::filesystem::path& path) {
  std::error_code ec;
  const auto st = std::filesystem::status(path, ec);
  if (st.type() == std::filesystem::file_type::not_found)
    throw CheckpointError(path, "no such file (nothing to resume from)");
  if (st.type() == std::filesystem::file_type::directory) throw CheckpointError(path, "is a directory, not a checkpoint");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CheckpointError(path, "cannot open for reading: " + errno_text(errno));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw CheckpointError(path, "read error: " + errno_text(errno));
  return parse_checkpoint(text, path);
}

Checkpoint parse_checkpoint(std::string_view file_bytes, const std::filesystem::path& path) {
  const std::string text(file_bytes);
  if (text.empty()) throw CheckpointError(path, "empty file (truncated checkpoint?)");

  std::size_t pos = 0;
  std::string_view line;
  if (!next_line(text, pos, line) || line != kMagic) {
    if (std::string_view(text).substr(0, std::min(text.size(), kMagic.size())) == kMagic.substr(0, std::min(text.size(), kMagic.size())))
      throw CheckpointError(path, "truncated checkpoint: the header is incomplete");
    throw CheckpointError(path, "not an spsarl checkpoint (wrong magic line)");
  }
  std::uint32_t version = 0;
  if (!next_line(text, pos, line)) throw CheckpointError(path, "truncated checkpoint: the header is incomplete");
  if (!header_value(line, "format_version", version) || version == 0)
    throw CheckpointError(path, "corrupted checkpoint: bad format_version line");
  if (version > kCheckpointFormatVersion)
    throw CheckpointError(path, fmt::format("written by a newer spsarl: format {} > {}; upgrade spsarl to resume it",
                                            version, kCheckpointFormatVersion));
  std::uint64_t bytes = 0, checksum = 0;
  if (!next_line(text, pos, line)) throw CheckpointError(path, "truncated checkpoint: the header is incomplete");
  if (!header_value(line, "payload_bytes", bytes)) throw CheckpointError(path, "corrupted checkpoint: bad payload_bytes line");
  if (!next_line(text, pos, line)) throw CheckpointError(path, "truncated checkpoint: the header is incomplete");
  if (!header_value(line, "payload_fnv1a64", checksum, 16))
    throw CheckpointError(path, "corrupted checkpoint: bad payload_fnv1a64 line");
  if (!next_line(text, pos, line)) throw CheckpointError(path, "truncated checkpoint: the header is incomplete");
  if (!line.empty()) throw CheckpointError(path, "corrupted checkpoint: no empty line after the header");

  const std::size_t have = text.size() - pos;
  if (have < bytes)
    throw CheckpointError(path, fmt::format("truncated checkpoint: payload has {} of {} bytes", have, bytes));
  if (have > bytes)
    throw CheckpointError(path, fmt::format("corrupted checkpoint: {} bytes after the payload", have - bytes));
  const std::string payload = text.substr(pos);
  if (const std::uint64_t h = spsarl::fnv1a64(payload); h != checksum)
    throw CheckpointError(path, fmt::format("corrupted checkpoint: payload checksum {:016x} != {:016x} in the header", h,
                                            checksum));
  Checkpoint c;
  try {
    c = decode_payload(payload);
  } catch (const std::exception& e) {
    throw CheckpointError(path, std::string("corrupted checkpoint: cannot parse the payload: ") + e.what());
  }
  if (c.format_version != version)
    throw CheckpointError(path, fmt::format("corrupted checkpoint: payload format {} != header format {}",
                                            c.format_version, version));
  return c;
}

}  // namespace spsarl::io
