// HDF5 C API helpers for the run log: handles, error text, typed attributes and datasets.
#include "hdf5_util.hpp"

#include <algorithm>
#include <mutex>
#include <string>

namespace spsarl::io::detail {

void silence_hdf5_errors() {
  static std::once_flag once;
  // HDF5 prints a full error stack to stderr on every failed call by default; we report the
  // failure as an exception instead, so the stack would only be noise.
  std::call_once(once, [] { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); });
}

namespace {
herr_t collect_error(unsigned /*n*/, const H5E_error2_t* err, void* data) {
  auto* out = static_cast<std::vector<std::string>*>(data);
  std::string text = err->func_name ? err->func_name : "";
  if (err->desc && *err->desc) text += (text.empty() ? "" : ": ") + std::string(err->desc);
  out->push_back(std::move(text));
  return 0;
}
}  // namespace

std::string hdf5_error_text() {
  std::vector<std::string> entries;
  H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, collect_error, &entries);
  H5Eclear2(H5E_DEFAULT);
  if (entries.empty()) return {};
  // The outermost entry is the API call, the innermost usually carries errno or the reason
  // ("file signature not found", "truncated file"); the middle is HDF5's internal call chain.
  std::string text = entries.size() == 1 ? entries.front() : entries.front() + "; " + entries.back();
  // Some entries (sec2 write failures) embed ctime() output with its newline.
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text;
}

bool Handle::reset() noexcept {
  if (id_ < 0) return true;
  herr_t status = 0;
  switch (H5Iget_type(id_)) {
    case H5I_FILE:
      status = H5Fclose(id_);
      break;
    case H5I_GROUP:
      status = H5Gclose(id_);
      break;
    case H5I_DATASET:
      status = H5Dclose(id_);
      break;
    case H5I_DATASPACE:
      status = H5Sclose(id_);
      break;
    case H5I_DATATYPE:
      status = H5Tclose(id_);
      break;
    case H5I_ATTR:
      status = H5Aclose(id_);
      break;
    case H5I_GENPROP_LST:
      status = H5Pclose(id_);
      break;
    default:
      status = H5Idec_ref(id_);
      break;
  }
  id_ = H5I_INVALID_HID;
  return status >= 0;
}

Handle checked(hid_t id, const std::filesystem::path& path, const std::string& what) {
  if (id < 0) fail(path, what);
  return Handle(id);
}

void check(herr_t status, const std::filesystem::path& path, const std::string& what) {
  if (status < 0) fail(path, what);
}

Handle string_type(const std::filesystem::path& path) {
  Handle t = checked(H5Tcopy(H5T_C_S1), path, "cannot create string type");
  check(H5Tset_size(t.get(), H5T_VARIABLE), path, "cannot create string type");
  check(H5Tset_cset(t.get(), H5T_CSET_UTF8), path, "cannot create string type");
  return t;
}

bool has_link(hid_t loc, const std::string& name, const std::filesystem::path& path) {
  htri_t e = H5Lexists(loc, name.c_str(), H5P_DEFAULT);
  if (e < 0) fail(path, "cannot look up '" + name + "'");
  return e > 0;
}

bool has_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path) {
  htri_t e = H5Aexists(obj, name.c_str());
  if (e < 0) fail(path, "cannot look up attribute '" + name + "'");
  return e > 0;
}

namespace {
void write_attribute(hid_t obj, const std::string& name, hid_t file_type, hid_t mem_type, const void* value,
                     const std::filesystem::path& path) {
  if (has_attribute(obj, name, path)) {
    check(H5Adelete(obj, name.c_str()), path, "cannot replace attribute '" + name + "'");
  }
  Handle space = checked(H5Screate(H5S_SCALAR), path, "cannot create dataspace");
  Handle attr = checked(H5Acreate2(obj, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT), path,
                        "cannot create attribute '" + name + "'");
  check(H5Awrite(attr.get(), mem_type, value), path, "cannot write attribute '" + name + "'");
}

Handle open_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path) {
  if (!has_attribute(obj, name, path)) {
    throw RunLogFormatError(path, "attribute '" + name + "' is missing");
  }
  Handle attr = checked(H5Aopen(obj, name.c_str(), H5P_DEFAULT), path, "cannot open attribute '" + name + "'");
  // H5Aread writes every element of the attribute: reading an array attribute of a hand-made
  // or damaged file into one value would overflow it (found by tests/fuzz/fuzz_run_log).
  Handle space = checked(H5Aget_space(attr.get()), path, "cannot read shape of attribute '" + name + "'");
  const hssize_t n = H5Sget_simple_extent_npoints(space.get());
  if (n != 1) {
    throw RunLogFormatError(path, "attribute '" + name + "' holds " + std::to_string(n) + " values, not one");
  }
  return attr;
}

template <class T>
T read_scalar_attribute(hid_t obj, const std::string& name, hid_t mem_type, const std::filesystem::path& path) {
  Handle attr = open_attribute(obj, name, path);
  T value{};
  check(H5Aread(attr.get(), mem_type, &value), path, "cannot read attribute '" + name + "'");
  return value;
}
}  // namespace

void write_string_attribute(hid_t obj, const std::string& name, std::string_view value,
                            const std::filesystem::path& path) {
  Handle t = string_type(path);
  std::string text(value);  // NUL-terminated copy for the C API
  const char* ptr = text.c_str();
  write_attribute(obj, name, t.get(), t.get(), &ptr, path);
}

void write_int64_attribute(hid_t obj, const std::string& name, std::int64_t value, const std::filesystem::path& path) {
  write_attribute(obj, name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value, path);
}

void write_uint64_attribute(hid_t obj, const std::string& name, std::uint64_t value,
                            const std::filesystem::path& path) {
  write_attribute(obj, name, H5T_STD_U64LE, H5T_NATIVE_UINT64, &value, path);
}

void write_double_attribute(hid_t obj, const std::string& name, double value, const std::filesystem::path& path) {
  write_attribute(obj, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value, path);
}

H5T_class_t attribute_class(hid_t obj, const std::string& name, const std::filesystem::path& path) {
  Handle attr = open_attribute(obj, name, path);
  Handle t = checked(H5Aget_type(attr.get()), path, "cannot read type of attribute '" + name + "'");
  return H5Tget_class(t.get());
}

std::string read_string_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path) {
  Handle attr = open_attribute(obj, name, path);
  Handle ft = checked(H5Aget_type(attr.get()), path, "cannot read type of attribute '" + name + "'");
  if (H5Tget_class(ft.get()) != H5T_STRING) {
    throw RunLogFormatError(path, "attribute '" + name + "' is not a string");
  }
  if (H5Tis_variable_str(ft.get()) > 0) {
    Handle mt = string_type(path);
    char* ptr = nullptr;
    check(H5Aread(attr.get(), mt.get(), &ptr), path, "cannot read attribute '" + name + "'");
    std::string out = ptr ? ptr : "";
    H5free_memory(ptr);
    return out;
  }
  // Fixed-length strings (files written by other tools, e.g. h5py with numpy bytes). The type's
  // size must be stored in the file before it is allocated (a damaged type can claim 4 GB).
  std::size_t size = H5Tget_size(ft.get());
  if (size == 0 || size > H5Aget_storage_size(attr.get())) {
    throw RunLogFormatError(path, "attribute '" + name + "' is a " + std::to_string(size) + "-byte string with " +
                                      std::to_string(H5Aget_storage_size(attr.get())) + " bytes stored");
  }
  std::string out(size, '\0');
  Handle mt = checked(H5Tcopy(H5T_C_S1), path, "cannot create string type");
  check(H5Tset_size(mt.get(), size), path, "cannot create string type");
  check(H5Aread(attr.get(), mt.get(), out.data()), path, "cannot read attribute '" + name + "'");
  out.resize(out.find('\0') == std::string::npos ? size : out.find('\0'));
  return out;
}

std::int64_t read_int64_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path) {
  return read_scalar_attribute<std::int64_t>(obj, name, H5T_NATIVE_INT64, path);
}

std::uint64_t read_uint64_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path) {
  return read_scalar_attribute<std::uint64_t>(obj, name, H5T_NATIVE_UINT64, path);
}

double read_double_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path) {
  return read_scalar_attribute<double>(obj, name, H5T_NATIVE_DOUBLE, path);
}

namespace {
herr_t collect_attribute_name(hid_t /*obj*/, const char* name, const H5A_info_t* /*info*/, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
herr_t collect_link_name(hid_t /*group*/, const char* name, const H5L_info_t* /*info*/, void* data) {
  static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}
}  // namespace

std::vector<std::string> attribute_names(hid_t obj, const std::filesystem::path& path) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  // Creation order is only available where the creator tracked it (the config group does);
  // elsewhere fall back to name order.
  if (H5Aiterate2(obj, H5_INDEX_CRT_ORDER, H5_ITER_INC, &idx, collect_attribute_name, &names) < 0) {
    H5Eclear2(H5E_DEFAULT);
    names.clear();
    idx = 0;
    check(H5Aiterate2(obj, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_attribute_name, &names), path,
          "cannot list attributes");
  }
  return names;
}

std::vector<std::string> link_names(hid_t group, const std::filesystem::path& path) {
  std::vector<std::string> names;
  hsize_t idx = 0;
  check(H5Literate(group, H5_INDEX_NAME, H5_ITER_INC, &idx, collect_link_name, &names), path,
        "cannot list group members");
  return names;
}

namespace {
void remove_link_if_present(hid_t loc, const std::string& name, const std::filesystem::path& path) {
  if (has_link(loc, name, path)) {
    check(H5Ldelete(loc, name.c_str(), H5P_DEFAULT), path, "cannot replace '" + name + "'");
  }
}

Handle open_dataset(hid_t loc, const std::string& name, const std::filesystem::path& path) {
  if (!has_link(loc, name, path)) {
    throw RunLogFormatError(path, "dataset '" + name + "' is missing");
  }
  return checked(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), path, "cannot open dataset '" + name + "'");
}

template <class T>
std::vector<T> read_dataset(hid_t loc, const std::string& name, hid_t mem_type, const std::filesystem::path& path) {
  Handle ds = open_dataset(loc, name, path);
  std::vector<T> out(dataset_length(ds.get(), name, path));
  if (!out.empty()) {
    check(H5Dread(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), path,
          "cannot read dataset '" + name + "'");
  }
  return out;
}
}  // namespace

void write_fixed_dataset(hid_t loc, const std::string& name, hid_t mem_type, hid_t file_type, const void* data,
                         std::size_t n, const std::filesystem::path& path) {
  remove_link_if_present(loc, name, path);
  hsize_t dims[1] = {n};
  Handle space = checked(H5Screate_simple(1, dims, nullptr), path, "cannot create dataspace");
  Handle ds = checked(H5Dcreate2(loc, name.c_str(), file_type, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                      path, "cannot create dataset '" + name + "'");
  if (n > 0) {
    check(H5Dwrite(ds.get(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), path,
          "cannot write dataset '" + name + "'");
  }
}

void write_string_dataset(hid_t loc, const std::string& name, const std::vector<std::string>& v,
                          const std::filesystem::path& path) {
  std::vector<const char*> ptrs;
  ptrs.reserve(v.size());
  for (const std::string& s : v) ptrs.push_back(s.c_str());
  Handle t = string_type(path);
  write_fixed_dataset(loc, name, t.get(), t.get(), ptrs.data(), ptrs.size(), path);
}

void describe_dataset(hid_t loc, const std::string& name, std::string_view units, std::string_view description,
                      const std::filesystem::path& path) {
  Handle ds = checked(H5Dopen2(loc, name.c_str(), H5P_DEFAULT), path, "cannot open dataset '" + name + "'");
  write_string_attribute(ds.get(), "units", units, path);
  write_string_attribute(ds.get(), "description", description, path);
}

std::size_t dataset_length(hid_t dataset, const std::string& name, const std::filesystem::path& path) {
  const DatasetLength n = dataset_length_and_stored(dataset, name, path);
  // Every reader allocates the length it is told, and a damaged or hand-made file can claim
  // 2^64 elements (a chunked dataset extended without writing is even valid HDF5). The run
  // log's datasets are unfiltered and written as they grow, so a real one stores at least
  // length x element size bytes: refuse a longer claim before anything is allocated.
  if (n.stored < n.claimed) {
    throw RunLogFormatError(path, "dataset '" + name + "' claims " + std::to_string(n.claimed) +
                                      " elements but stores " + std::to_string(n.stored_bytes) +
                                      " bytes (damaged file?)");
  }
  return n.claimed;
}

DatasetLength dataset_length_and_stored(hid_t dataset, const std::string& name, const std::filesystem::path& path) {
  Handle space = checked(H5Dget_space(dataset), path, "cannot read shape of '" + name + "'");
  if (H5Sget_simple_extent_ndims(space.get()) != 1) {
    throw RunLogFormatError(path, "dataset '" + name + "' is not one-dimensional");
  }
  hsize_t dims[1] = {0};
  check(H5Sget_simple_extent_dims(space.get(), dims, nullptr), path, "cannot read shape of '" + name + "'");
  DatasetLength n;
  n.claimed = static_cast<std::size_t>(dims[0]);
  if (dims[0] > 0) {
    Handle type = checked(H5Dget_type(dataset), path, "cannot read type of '" + name + "'");
    const std::size_t element = H5Tget_size(type.get());
    n.stored_bytes = H5Dget_storage_size(dataset);
    n.stored = element == 0 ? 0 : static_cast<std::size_t>(n.stored_bytes / element);
  }
  return n;
}

std::vector<double> read_double_dataset(hid_t loc, const std::string& name, const std::filesystem::path& path) {
  return read_dataset<double>(loc, name, H5T_NATIVE_DOUBLE, path);
}

std::vector<std::int64_t> read_int64_dataset(hid_t loc, const std::string& name, const std::filesystem::path& path) {
  return read_dataset<std::int64_t>(loc, name, H5T_NATIVE_INT64, path);
}

std::vector<std::string> read_string_dataset(hid_t loc, const std::string& name, const std::filesystem::path& path) {
  Handle ds = open_dataset(loc, name, path);
  std::size_t n = dataset_length(ds.get(), name, path);
  std::vector<std::string> out;
  if (n == 0) return out;
  Handle mt = string_type(path);
  std::vector<char*> ptrs(n, nullptr);
  check(H5Dread(ds.get(), mt.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, ptrs.data()), path,
        "cannot read dataset '" + name + "'");
  out.reserve(n);
  for (char* p : ptrs) {
    out.emplace_back(p ? p : "");
    H5free_memory(p);
  }
  return out;
}

}  // namespace spsarl::io::detail
