// The linear-policy file (linear_policy_file.hpp): read with every check, written whole.
#include "spsarl/runlog/linear_policy_file.hpp"

#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "file_image.hpp"
#include "hdf5_util.hpp"
#include "spsarl/runlog/run_log.hpp"
#include "spsarl/version.hpp"

namespace spsarl::io {
namespace {

using detail::check;
using detail::checked;
using detail::Handle;

[[noreturn]] void refuse_policy(const std::filesystem::path& path, const std::string& why) {
  throw std::runtime_error("linear policy " + path.string() + ": " + why);
}

// The dataset's dimensions, refused unless it has `rank` of them.
std::vector<hsize_t> policy_dims(hid_t file, const char* name, int rank, const std::filesystem::path& path) {
  Handle ds = checked(H5Dopen2(file, name, H5P_DEFAULT), path, std::string("cannot open dataset ") + name);
  Handle space = checked(H5Dget_space(ds.get()), path, std::string("cannot read the shape of ") + name);
  const int n = H5Sget_simple_extent_ndims(space.get());
  if (n != rank)
    refuse_policy(path,
                  std::string(name) + " has " + std::to_string(n) + " dimensions, expected " + std::to_string(rank));
  std::vector<hsize_t> d(static_cast<std::size_t>(rank));
  H5Sget_simple_extent_dims(space.get(), d.data(), nullptr);
  return d;
}

std::vector<double> policy_values(hid_t file, const char* name, std::size_t count, const std::filesystem::path& path) {
  Handle ds = checked(H5Dopen2(file, name, H5P_DEFAULT), path, std::string("cannot open dataset ") + name);
  if (H5Tget_class(Handle(H5Dget_type(ds.get())).get()) != H5T_FLOAT)
    refuse_policy(path, std::string(name) + " is not a floating-point dataset (float64 expected)");
  std::vector<double> v(count);
  if (count > 0)
    check(H5Dread(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), path,
          std::string("cannot read ") + name);
  for (const double x : v)
    if (!std::isfinite(x)) refuse_policy(path, std::string(name) + " holds a value that is not finite");
  return v;
}

std::optional<Eigen::VectorXd> policy_vector(hid_t file, const char* name, Eigen::Index want, const char* of,
                                             const std::filesystem::path& path) {
  if (!detail::has_link(file, name, path)) return std::nullopt;
  const std::vector<hsize_t> d = policy_dims(file, name, 1, path);
  if (static_cast<Eigen::Index>(d[0]) != want)
    refuse_policy(
        path, std::string(name) + " has " + std::to_string(d[0]) + " values, W has " + std::to_string(want) + " " + of);
  const std::vector<double> v = policy_values(file, name, static_cast<std::size_t>(d[0]), path);
  return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size())));
}

void check_policy(const LinearPolicyFile& p, const std::filesystem::path& path) {
  if (p.W.rows() < 1 || p.W.cols() < 1) refuse_policy(path, "W must have at least one row and one column");
  if (!p.W.allFinite()) refuse_policy(path, "W holds a value that is not finite");
  const auto same = [&](const std::optional<Eigen::VectorXd>& v, Eigen::Index n, const char* name) {
    if (v && (v->size() != n || !v->allFinite()))
      refuse_policy(path, std::string(name) + " must have " + std::to_string(n) + " finite values");
  };
  same(p.b, p.W.rows(), "b");
  same(p.obs_mean, p.W.cols(), "obs_mean");
  same(p.obs_std, p.W.cols(), "obs_std");
  if (p.obs_std && !(p.obs_std->array() > 0.0).all()) refuse_policy(path, "obs_std must be > 0 everywhere");
  for (const std::string& s : p.env_settings)
    if (!((s.starts_with("env.params.") && s.find('=') > std::string_view("env.params.").size()) ||
          s.starts_with("env.max_episode_steps=")) ||
        s.find('=') == std::string::npos || s.find('\n') != std::string::npos)
      refuse_policy(path, "@env_settings: '" + s + "' is not env.max_episode_steps=N or env.params.NAME=VALUE");
}

void write_policy_vector(hid_t f, const char* name, const Eigen::VectorXd& v, const std::filesystem::path& path) {
  detail::write_fixed_dataset(f, name, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, v.data(), static_cast<std::size_t>(v.size()),
                              path);
}

}  // namespace

LinearPolicyFile read_linear_policy(const std::filesystem::path& path) {
  detail::silence_hdf5_errors();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) refuse_policy(path, "no such file");
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    refuse_policy(path, "not an HDF5 file");
  }
  LinearPolicyFile p;
  try {
    Handle f = checked(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), path, "cannot open file");
    if (!detail::has_link(f.get(), "W", path)) refuse_policy(path, "it has no dataset W (actions × observations)");
    const std::vector<hsize_t> d = policy_dims(f.get(), "W", 2, path);
    const auto rows = static_cast<Eigen::Index>(d[0]), cols = static_cast<Eigen::Index>(d[1]);
    if (rows < 1 || cols < 1 || rows > 100000 || cols > 100000)
      refuse_policy(path, "W is " + std::to_string(d[0]) + " × " + std::to_string(d[1]) +
                              ": it must have 1 to 100000 rows (actions) and columns (observations)");
    const std::vector<double> w = policy_values(f.get(), "W", static_cast<std::size_t>(rows * cols), path);
    // HDF5 stores rows one after another (C order).
    p.W =
        Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(w.data(), rows, cols);
    p.b = policy_vector(f.get(), "b", rows, "rows (actions)", path);
    p.obs_mean = policy_vector(f.get(), "obs_mean", cols, "columns (observations)", path);
    p.obs_std = policy_vector(f.get(), "obs_std", cols, "columns (observations)", path);
    if (detail::has_attribute(f.get(), "clip_actions", path)) {
      const std::int64_t clip = detail::read_int64_attribute(f.get(), "clip_actions", path);
      if (clip != 0 && clip != 1) refuse_policy(path, "@clip_actions must be 0 or 1, got " + std::to_string(clip));
      p.clip_actions = clip == 1;
    }
    if (detail::has_attribute(f.get(), "env_id", path))
      p.env_id = detail::read_string_attribute(f.get(), "env_id", path);
    if (detail::has_attribute(f.get(), "source", path))
      p.source = detail::read_string_attribute(f.get(), "source", path);
    if (detail::has_attribute(f.get(), "env_settings", path)) {
      std::istringstream lines(detail::read_string_attribute(f.get(), "env_settings", path));
      for (std::string line; std::getline(lines, line);)
        if (!line.empty()) p.env_settings.push_back(line);
    }
  } catch (const RunLogError& e) {
    refuse_policy(path, e.what());
  }
  check_policy(p, path);
  return p;
}

void write_linear_policy(const std::filesystem::path& path, const LinearPolicyFile& p) {
  detail::silence_hdf5_errors();
  check_policy(p, path);
  std::error_code ec;
  if (std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::not_found)
    refuse_policy(path, "file exists; it is never replaced (choose another --out)");
  const std::filesystem::path parent = path.has_parent_path() ? path.parent_path() : ".";
  if (!std::filesystem::is_directory(parent, ec))
    refuse_policy(path, "its directory " + parent.string() + " does not exist");
  std::vector<unsigned char> image;
  try {
    image = detail::file_image(path, [&](hid_t f) {
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> w = p.W;
      const hsize_t dims[2] = {static_cast<hsize_t>(w.rows()), static_cast<hsize_t>(w.cols())};
      Handle space = checked(H5Screate_simple(2, dims, nullptr), path, "cannot create dataspace");
      Handle ds = checked(H5Dcreate2(f, "W", H5T_IEEE_F64LE, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                          "cannot create dataset W");
      check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, w.data()), path, "cannot write W");
      if (p.b) write_policy_vector(f, "b", *p.b, path);
      if (p.obs_mean) write_policy_vector(f, "obs_mean", *p.obs_mean, path);
      if (p.obs_std) write_policy_vector(f, "obs_std", *p.obs_std, path);
      detail::write_int64_attribute(f, "clip_actions", p.clip_actions ? 1 : 0, path);
      detail::write_string_attribute(f, "env_id", p.env_id, path);
      detail::write_string_attribute(f, "source", p.source, path);
      if (!p.env_settings.empty()) {
        std::string lines;
        for (const std::string& s : p.env_settings) lines += s + "\n";
        detail::write_string_attribute(f, "env_settings", lines, path);
      }
      detail::write_string_attribute(f, "spsarl_version", kVersion, path);
    });
  } catch (const RunLogError& e) {
    refuse_policy(path, e.what());
  }
  const char* what = "";
  if (const int e = detail::publish_image(path, image, false, what); e != 0)
    refuse_policy(path, std::string(what) + ": " + std::strerror(e));
}

}  // namespace spsarl::io
