// Checkpoint save/load: the header (magic, format version, lengths, FNV-1a), the payload (a
// Boost text archive of the fields, then the state vectors' raw values, streamed in chunks
// straight from and into the vectors), and the atomic write-fsync-rename sequence. Format
// documented in include/spsarl/checkpoint/checkpoint.hpp.
#include "spsarl/checkpoint/checkpoint.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <string_view>
#include <type_traits>
#include <vector>

#include "payload.hpp"
#include "spsarl/core/hash.hpp"
#include "spsarl/core/temp_file.hpp"

namespace spsarl::io {

CheckpointError::CheckpointError(const std::filesystem::path& path, const std::string& what)
    : std::runtime_error("checkpoint " + path.string() + ": " + what), path_(path) {}

namespace {

constexpr std::string_view kMagic = "spsarl-checkpoint";

// Formats 2 and 3 write the values as the host's doubles; every platform spsarl builds on is
// little-endian, and the format says so.
static_assert(std::endian::native == std::endian::little, "checkpoint formats 2 to 4 store little-endian doubles");

// Bytes hashed, written or read per system call: large enough to amortise the calls, small
// enough that the hash reads them while they are still in the cache.
constexpr std::size_t kChunkBytes = std::size_t{4} << 20;

std::string errno_text(int e) { return std::strerror(e); }

// The header (formats 2 to 4). Its numbers have fixed widths so that the header written before the
// payload (with zeros) and the one written over it afterwards have the same length.
std::string header_v2(std::uint64_t payload_bytes, std::uint64_t checksum, std::uint64_t archive_bytes) {
  return fmt::format("{}\nformat_version {}\npayload_bytes {:020}\npayload_fnv1a64 {:016x}\narchive_bytes {:020}\n\n",
                     kMagic, kCheckpointFormatVersion, payload_bytes, checksum, archive_bytes);
}

// An open file written in order; `hashed` bytes also feed the payload checksum.
class FileWriter {
 public:
  explicit FileWriter(const std::filesystem::path& path) : path_(path) {
    // Never through a symbolic link at the temporary name (create_temp_file).
    fd_ = create_temp_file(path);
    if (fd_ < 0) throw CheckpointError(path, "cannot create file: " + errno_text(-fd_));
  }
  FileWriter(const FileWriter&) = delete;
  FileWriter& operator=(const FileWriter&) = delete;
  ~FileWriter() {
    if (fd_ >= 0) ::close(fd_);
  }

  void put(const char* data, std::size_t size, std::uint64_t offset) {
    for (std::size_t done = 0; done < size;) {
      const ssize_t n = ::pwrite(fd_, data + done, size - done, static_cast<off_t>(offset + done));
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw CheckpointError(path_, "cannot write: " + errno_text(errno));
      done += static_cast<std::size_t>(n);
    }
  }
  void append(const char* data, std::size_t size) {
    put(data, size, end_);
    end_ += size;
  }
  void append_hashed(const char* data, std::size_t size) {
    for (std::size_t at = 0; at < size; at += kChunkBytes) {
      const std::size_t n = std::min(kChunkBytes, size - at);
      hash_.add(std::string_view(data + at, n));
      append(data + at, n);
    }
    payload_bytes_ += size;
  }
  // fsync, so that ENOSPC and EIO surface here, not after the rename.
  void sync_and_close() {
    if (::fsync(fd_) != 0) throw CheckpointError(path_, "cannot fsync: " + errno_text(errno));
    const int fd = fd_;
    fd_ = -1;
    if (::close(fd) != 0) throw CheckpointError(path_, "cannot close: " + errno_text(errno));
  }
  [[nodiscard]] std::uint64_t checksum() const noexcept { return hash_.value(); }
  [[nodiscard]] std::uint64_t payload_bytes() const noexcept { return payload_bytes_; }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t end_ = 0;
  std::uint64_t payload_bytes_ = 0;
  Fnv1a64 hash_;
};

// The vectors whose values follow the archive, in file order: the state in name order, then θ_best
// and its observation statistics (empty in a format 3 file).
template <class C>  // Checkpoint or const Checkpoint
auto value_order(C& c) {
  std::vector<std::conditional_t<std::is_const_v<C>, const Eigen::VectorXd, Eigen::VectorXd>*> out;
  for (auto& [name, v] : c.state) out.push_back(&v);
  if (c.best) {
    out.push_back(&c.best->theta);
    out.push_back(&c.best->observation_stats);
  }
  return out;
}

// Writes the whole file: a placeholder header, the archive, each vector's values from its own
// memory (no copy of θ is made), then the real header over the placeholder.
void write_checkpoint_file(const std::filesystem::path& path, const Checkpoint& c, std::int64_t saved_unix_time) {
  std::string archive;
  try {
    archive = detail::encode_archive(c, saved_unix_time);
  } catch (const std::exception& e) {
    throw CheckpointError(path, std::string("cannot serialize: ") + e.what());
  }
  FileWriter out(path);
  const std::string placeholder = header_v2(0, 0, 0);
  out.append(placeholder.data(), placeholder.size());
  out.append_hashed(archive.data(), archive.size());
  for (const Eigen::VectorXd* v : value_order(c))
    out.append_hashed(reinterpret_cast<const char*>(v->data()), sizeof(double) * static_cast<std::size_t>(v->size()));
  const std::string header = header_v2(out.payload_bytes(), out.checksum(), archive.size());
  out.put(header.data(), header.size(), 0);
  out.sync_and_close();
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

// Random access to a checkpoint's bytes: a file (read with pread, never whole) or a buffer.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  [[nodiscard]] virtual std::uint64_t size() const = 0;
  /// Exactly `n` bytes at `offset` into `dst` (the caller keeps offset + n <= size()).
  virtual void read(std::uint64_t offset, char* dst, std::size_t n) const = 0;
};

class MemorySource : public ByteSource {
 public:
  explicit MemorySource(std::string_view bytes) : bytes_(bytes) {}
  [[nodiscard]] std::uint64_t size() const override { return bytes_.size(); }
  void read(std::uint64_t offset, char* dst, std::size_t n) const override {
    std::memcpy(dst, bytes_.data() + offset, n);
  }

 private:
  std::string_view bytes_;
};

class FileSource : public ByteSource {
 public:
  explicit FileSource(const std::filesystem::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw CheckpointError(path, "cannot open for reading: " + errno_text(errno));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
      const int e = errno;
      ::close(fd_);
      throw CheckpointError(path, "cannot stat: " + errno_text(e));
    }
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
  FileSource(const FileSource&) = delete;
  FileSource& operator=(const FileSource&) = delete;
  ~FileSource() override { ::close(fd_); }
  [[nodiscard]] std::uint64_t size() const override { return size_; }
  void read(std::uint64_t offset, char* dst, std::size_t n) const override {
    for (std::size_t done = 0; done < n;) {
      const ssize_t got = ::pread(fd_, dst + done, n - done, static_cast<off_t>(offset + done));
      if (got < 0 && errno == EINTR) continue;
      if (got < 0) throw CheckpointError(path_, "read error: " + errno_text(errno));
      if (got == 0) throw CheckpointError(path_, "truncated checkpoint: the file shrank while it was read");
      done += static_cast<std::size_t>(got);
    }
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

std::string read_string(const ByteSource& src, std::uint64_t offset, std::uint64_t n) {
  std::string s(n, '\0');
  src.read(offset, s.data(), s.size());
  return s;
}

// What the header says about the payload.
struct Header {
  std::uint32_t version = 0;
  std::uint64_t payload_bytes = 0;
  std::uint64_t checksum = 0;
  std::uint64_t archive_bytes = 0;  // formats 2 to 4
  std::uint64_t payload_offset = 0;
};

// The header is short; it must lie within the first few kilobytes.
constexpr std::uint64_t kHeaderWindow = 4096;

Header parse_header(const ByteSource& src, const std::filesystem::path& path) {
  const std::string text = read_string(src, 0, std::min(src.size(), kHeaderWindow));
  auto truncated = [&] { return CheckpointError(path, "truncated checkpoint: the header is incomplete"); };
  std::size_t pos = 0;
  std::string_view line;
  if (!next_line(text, pos, line) || line != kMagic) {
    if (std::string_view(text).substr(0, std::min(text.size(), kMagic.size())) ==
        kMagic.substr(0, std::min(text.size(), kMagic.size())))
      throw truncated();
    throw CheckpointError(path, "not an spsarl checkpoint (wrong magic line)");
  }
  Header h;
  if (!next_line(text, pos, line)) throw truncated();
  if (!header_value(line, "format_version", h.version) || h.version == 0)
    throw CheckpointError(path, "corrupted checkpoint: bad format_version line");
  if (h.version > kCheckpointFormatVersion)
    throw CheckpointError(path, fmt::format("written by a newer spsarl: format {} > {}; upgrade spsarl to resume it",
                                            h.version, kCheckpointFormatVersion));
  if (!next_line(text, pos, line)) throw truncated();
  if (!header_value(line, "payload_bytes", h.payload_bytes))
    throw CheckpointError(path, "corrupted checkpoint: bad payload_bytes line");
  if (!next_line(text, pos, line)) throw truncated();
  if (!header_value(line, "payload_fnv1a64", h.checksum, 16))
    throw CheckpointError(path, "corrupted checkpoint: bad payload_fnv1a64 line");
  if (h.version >= 2) {
    if (!next_line(text, pos, line)) throw truncated();
    if (!header_value(line, "archive_bytes", h.archive_bytes) || h.archive_bytes > h.payload_bytes)
      throw CheckpointError(path, "corrupted checkpoint: bad archive_bytes line");
  }
  if (!next_line(text, pos, line)) throw truncated();
  if (!line.empty()) throw CheckpointError(path, "corrupted checkpoint: no empty line after the header");
  h.payload_offset = pos;
  return h;
}

// Length and checksum of the payload, read in chunks: nothing of it is decoded before both hold.
void verify_payload(const ByteSource& src, const Header& h, const std::filesystem::path& path) {
  const std::uint64_t have = src.size() - h.payload_offset;
  if (have < h.payload_bytes)
    throw CheckpointError(path, fmt::format("truncated checkpoint: payload has {} of {} bytes", have, h.payload_bytes));
  if (have > h.payload_bytes)
    throw CheckpointError(path,
                          fmt::format("corrupted checkpoint: {} bytes after the payload", have - h.payload_bytes));
  Fnv1a64 hash;
  std::string chunk(static_cast<std::size_t>(std::min<std::uint64_t>(kChunkBytes, h.payload_bytes)), '\0');
  for (std::uint64_t at = 0; at < h.payload_bytes; at += chunk.size()) {
    const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(chunk.size(), h.payload_bytes - at));
    src.read(h.payload_offset + at, chunk.data(), n);
    hash.add(std::string_view(chunk.data(), n));
  }
  if (hash.value() != h.checksum)
    throw CheckpointError(path, fmt::format("corrupted checkpoint: payload checksum {:016x} != {:016x} in the header",
                                            hash.value(), h.checksum));
}

// Decodes a verified payload; formats 2 to 4 read each vector's values straight into it.
Checkpoint decode(const ByteSource& src, const Header& h) {
  if (h.version == 1) return detail::decode_payload_v1(read_string(src, h.payload_offset, h.payload_bytes));
  const std::uint64_t value_bytes = h.payload_bytes - h.archive_bytes;
  Checkpoint c = detail::decode_archive(read_string(src, h.payload_offset, h.archive_bytes), value_bytes);
  std::uint64_t at = h.payload_offset + h.archive_bytes, used = 0;
  for (Eigen::VectorXd* v : value_order(c)) {
    const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(v->size());
    if (bytes == 0) continue;  // an empty vector's data() may be null, which memcpy must not get
    src.read(at, reinterpret_cast<char*>(v->data()), bytes);
    at += bytes;
    used += bytes;
  }
  if (used != value_bytes)
    throw std::runtime_error(fmt::format("the vectors hold {} bytes of values, the payload {}", used, value_bytes));
  return c;
}

Checkpoint parse(const ByteSource& src, const std::filesystem::path& path) {
  if (src.size() == 0) throw CheckpointError(path, "empty file (truncated checkpoint?)");
  const Header h = parse_header(src, path);
  verify_payload(src, h, path);
  Checkpoint c;
  try {
    c = decode(src, h);
  } catch (const CheckpointError&) {
    throw;
  } catch (const std::exception& e) {
    throw CheckpointError(path, std::string("corrupted checkpoint: cannot parse the payload: ") + e.what());
  }
  if (c.format_version != h.version)
    throw CheckpointError(
        path, fmt::format("corrupted checkpoint: payload format {} != header format {}", c.format_version, h.version));
  return c;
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

  const std::int64_t saved_unix_time =
      c.saved_unix_time != 0
          ? c.saved_unix_time
          : std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch())
                .count();
  try {
    write_checkpoint_file(tmp, c, saved_unix_time);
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
        throw CheckpointError(path,
                              "cannot keep the previous checkpoint as " + prev.string() + ": " + errno_text(errno));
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
  if (st.type() == std::filesystem::file_type::directory)
    throw CheckpointError(path, "is a directory, not a checkpoint");
  const FileSource src(path);
  return parse(src, path);
}

Checkpoint parse_checkpoint(std::string_view file_bytes, const std::filesystem::path& path) {
  const MemorySource src(file_bytes);
  return parse(src, path);
}

}  // namespace spsarl::io
