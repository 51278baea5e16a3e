// A run log read back generically (see log_tables.hpp): every link below the root, each
// dataset's values and each object's scalar attributes.
#include "spsarl/runlog/log_tables.hpp"

#include <hdf5.h>

#include "hdf5_util.hpp"
#include "spsarl/runlog/run_log.hpp"

namespace spsarl::io {
namespace {

using detail::checked;
using detail::Handle;

herr_t collect_path(hid_t /*group*/, const char* name, const H5L_info_t* info, void* data) {
  if (info->type == H5L_TYPE_HARD) static_cast<std::vector<std::string>*>(data)->emplace_back(name);
  return 0;
}

LogAttribute read_attribute(hid_t obj, const std::string& name, const std::filesystem::path& path) {
  Handle attr = checked(H5Aopen(obj, name.c_str(), H5P_DEFAULT), path, "cannot open attribute '" + name + "'");
  Handle space = checked(H5Aget_space(attr.get()), path, "cannot read attribute '" + name + "'");
  if (H5Sget_simple_extent_type(space.get()) != H5S_SCALAR) return std::string("(not a scalar: not exported)");
  switch (detail::attribute_class(obj, name, path)) {
    case H5T_STRING:
      return detail::read_string_attribute(obj, name, path);
    case H5T_FLOAT:
      return detail::read_double_attribute(obj, name, path);
    case H5T_INTEGER: {
      Handle t = checked(H5Aget_type(attr.get()), path, "cannot read type of attribute '" + name + "'");
      if (H5Tget_sign(t.get()) == H5T_SGN_NONE) return detail::read_uint64_attribute(obj, name, path);
      return detail::read_int64_attribute(obj, name, path);
    }
    default:
      return std::string("(another HDF5 type: not exported)");
  }
}

LogObject read_attributes(hid_t obj, const std::string& object_path, const std::filesystem::path& path) {
  LogObject o{object_path, {}};
  for (const std::string& a : detail::attribute_names(obj, path)) o.attributes.emplace(a, read_attribute(obj, a, path));
  return o;
}

}  // namespace

LogTables read_log_tables(const std::filesystem::path& path) {
  LogTables out;
  out.run = read_run(path).info.name;  // every check of a reader first, with its messages
  detail::silence_hdf5_errors();
  Handle file = checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path, "cannot open file");
  out.objects.push_back(read_attributes(file.get(), "/", path));
  std::vector<std::string> links;
  detail::check(H5Lvisit(file.get(), H5_INDEX_NAME, H5_ITER_INC, collect_path, &links), path, "cannot list the file");
  for (const std::string& link : links) {
    Handle obj = checked(H5Oopen(file.get(), link.c_str(), H5P_DEFAULT), path, "cannot open '" + link + "'");
    const std::string full = "/" + link;
    out.objects.push_back(read_attributes(obj.get(), full, path));
    if (H5Iget_type(obj.get()) != H5I_DATASET) continue;
    Handle space = checked(H5Dget_space(obj.get()), path, "cannot read shape of '" + link + "'");
    if (H5Sget_simple_extent_ndims(space.get()) != 1) {
      out.skipped.push_back(full + ": not one-dimensional");
      continue;
    }
    Handle type = checked(H5Dget_type(obj.get()), path, "cannot read type of '" + link + "'");
    LogDataset d{full, {}};
    switch (H5Tget_class(type.get())) {
      case H5T_FLOAT:
        d.values = detail::read_double_dataset(file.get(), link, path);
        break;
      case H5T_INTEGER:
        d.values = detail::read_int64_dataset(file.get(), link, path);
        break;
      case H5T_STRING:
        if (H5Tis_variable_str(type.get()) > 0) {
          d.values = detail::read_string_dataset(file.get(), link, path);
          break;
        }
        [[fallthrough]];
      default:
        out.skipped.push_back(full + ": of a type CSV export does not read");
        continue;
    }
    out.datasets.push_back(std::move(d));
  }
  return out;
}

}  // namespace spsarl::io
