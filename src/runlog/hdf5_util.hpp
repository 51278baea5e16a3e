// Private to the run log: RAII HDF5 handles and typed attribute/dataset helpers over the C API.
// Every helper takes the file's path so a failure becomes a RunLogError naming the file, with
// HDF5's own innermost error text appended instead of HDF5's stack dump on stderr.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "spsarl/runlog/run_log.hpp"

namespace spsarl::io::detail {

/// Turns HDF5's automatic error printing off (once per process); called by every entry point.
void silence_hdf5_errors();

/// Text of the current HDF5 error stack (outermost and innermost entries), then clears it.
std::string hdf5_error_text();

/// Throws E(path, what + HDF5's error text).
template <class E = RunLogError>
[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  std::string detail = hdf5_error_text();
  throw E(path, detail.empty() ? what : what + " (HDF5: " + detail + ")");
}

/// An owned hid_t, closed with the H5?close matching its kind.
class Handle {
 public:
  Handle() = default;
  explicit Handle(hid_t id) noexcept : id_(id) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, H5I_INVALID_HID);
    }
    return *this;
  }
  ~Handle() { reset(); }
  /// Closes now; returns false if HDF5 reported an error (only files can fail in practice).
  bool reset() noexcept;
  [[nodiscard]] hid_t get() const noexcept { return id_; }
  [[nodiscard]] bool valid() const noexcept { return id_ >= 0; }

 private:
  hid_t id_ = H5I_INVALID_HID;
};

/// Checks an id returned by HDF5; throws (naming `what`) if negative.
Handle checked(hid_t id, const std::filesystem::path& path, const std::string& what);
/// Checks a status returned by HDF5; throws (naming `what`) if negative.
void check(herr_t status, const std::filesystem::path& path, const std::string& what);

/// Variable-length UTF-8 string type (file and memory alike).
Handle string_type(const std::filesystem::path& path);

bool has_link(hid_t loc, const std::string& name, const std::filesystem::path& path);
bool has_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path);

// Attribute writers replace an existing attribute of the same name (its type may differ).
void write_string_attribute(hid_t obj, const std::string& name, std::string_view value,
                            const std::filesystem::path& path);
void write_int64_attribute(hid_t obj, const std::string& name, std::int64_t value, const std::filesystem::path& path);
void write_uint64_attribute(hid_t obj, const std::string& name, std::uint64_t value, const std::filesystem::path& path);
void write_double_attribute(hid_t obj, const std::string& name, double value, const std::filesystem::path& path);

/// Class of an attribute's type: H5T_STRING, H5T_INTEGER, H5T_FLOAT, ...
H5T_class_t attribute_class(hid_t obj, const std::string& name, const std::filesystem::path& path);
std::string read_string_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path);
std::int64_t read_int64_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path);
std::uint64_t read_uint64_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path);
double read_double_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path);
/// Names of an object's attributes, in creation order if tracked, else name order.
std::vector<std::string> attribute_names(hid_t obj, const std::filesystem::path& path);
/// Names of a group's links, in name order.
std::vector<std::string> link_names(hid_t group, const std::filesystem::path& path);

/// A fixed-size 1-D dataset with contiguous layout; replaces an existing link of that name.
/// `mem_type`/`file_type` e.g. H5T_NATIVE_DOUBLE/H5T_IEEE_F64LE; `data` holds `n` elements.
void write_fixed_dataset(hid_t loc, const std::string& name, hid_t mem_type, hid_t file_type, const void* data,
                         std::size_t n, const std::filesystem::path& path);
void write_string_dataset(hid_t loc, const std::string& name, const std::vector<std::string>& v,
                          const std::filesystem::path& path);
/// Writes the string attributes `units` and `description` of dataset `loc/name`.
void describe_dataset(hid_t loc, const std::string& name, std::string_view units, std::string_view description,
                      const std::filesystem::path& path);
/// Length of a 1-D dataset (throws RunLogFormatError if it is not 1-D).
/// A 1-D dataset's length as its dataspace claims it, and the elements its allocated storage
/// can hold (fewer in a damaged file, or after a write that failed half-way).
struct DatasetLength {
  std::size_t claimed = 0;
  std::size_t stored = 0;
  unsigned long long stored_bytes = 0;
};
DatasetLength dataset_length_and_stored(hid_t dataset, const std::string& name, const std::filesystem::path& path);

std::size_t dataset_length(hid_t dataset, const std::string& name, const std::filesystem::path& path);
std::vector<double> read_double_dataset(hid_t loc, const std::string& name, const std::filesystem::path& path);
std::vector<std::int64_t> read_int64_dataset(hid_t loc, const std::string& name, const std::filesystem::path& path);
std::vector<std::string> read_string_dataset(hid_t loc, const std::string& name, const std::filesystem::path& path);

}  // namespace spsarl::io::detail
