// The run log's theta_best dataset: θ_best in place, its attributes, and reading both back.
#include "theta_best_dataset.hpp"

#include <Eigen/Core>
#include <string>

#include "hdf5_util.hpp"

namespace spsarl::io::detail {
namespace {

constexpr const char* kName = "theta_best";

// The dataset's length, or -1 if there is none.
std::int64_t stored_length(hid_t run, const std::filesystem::path& path) {
  if (!has_link(run, kName, path)) return -1;
  Handle ds = checked(H5Dopen2(run, kName, H5P_DEFAULT), path, "cannot open dataset theta_best");
  return static_cast<std::int64_t>(dataset_length(ds.get(), kName, path));
}

void write_attributes(hid_t ds, const BestTheta& b, const std::filesystem::path& path) {
  write_int64_attribute(ds, "best_iteration", b.found() ? b.iteration : -1, path);
  write_double_attribute(ds, "best_eval_return", b.eval_return, path);
  write_int64_attribute(ds, "first_iteration", b.first_iteration, path);
  write_int64_attribute(ds, "next_iteration", b.next_iteration, path);
}

}  // namespace

void write_theta_best(hid_t run, const BestTheta& b, bool theta_changed, const std::function<void()>& flush,
                      const std::filesystem::path& path) {
  // Empty until an iteration had a non-NaN return: the preallocated values mean nothing yet.
  const auto n = b.found() ? static_cast<std::size_t>(b.theta.size()) : 0;
  if (stored_length(run, path) != static_cast<std::int64_t>(n)) {
    // New (or, after a resume from a checkpoint that did not track θ_best, emptied). The flush
    // first: HDF5 may put the new values in space freed since the last flush (e.g. by the
    // sessions/ rewrite of a resume), which the file on disk would still call another dataset's.
    flush();
    write_fixed_dataset(run, kName, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, b.theta.data(), n, path);
    describe_dataset(run, kName, "theta units",
                     "theta_best: the theta_{k+1} of the highest eval_return (row k = best_iteration) among "
                     "iterations first_iteration .. next_iteration-1; ties keep the earliest, NaN never counts; "
                     "empty while best_iteration = -1",
                     path);
  } else if (theta_changed && n > 0) {
    Handle ds = checked(H5Dopen2(run, kName, H5P_DEFAULT), path, "cannot open dataset theta_best");
    write_int64_attribute(ds.get(), "best_iteration", -1, path);
    flush();
    check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, b.theta.data()), path,
          "cannot write dataset theta_best");
  }
  {
    Handle ds = checked(H5Dopen2(run, kName, H5P_DEFAULT), path, "cannot open dataset theta_best");
    write_attributes(ds.get(), b, path);
  }
  flush();
}

std::optional<BestTheta> read_theta_best(hid_t run, const std::filesystem::path& path) {
  if (!has_link(run, kName, path)) return std::nullopt;
  const std::vector<double> values = read_double_dataset(run, kName, path);
  Handle ds = checked(H5Dopen2(run, kName, H5P_DEFAULT), path, "cannot open dataset theta_best");
  for (const char* a : {"best_iteration", "best_eval_return", "first_iteration", "next_iteration"})
    if (!has_attribute(ds.get(), a, path))
      throw RunLogFormatError(path, std::string("dataset theta_best lacks attribute ") + a);
  BestTheta b;
  b.iteration = read_int64_attribute(ds.get(), "best_iteration", path);
  b.eval_return = read_double_attribute(ds.get(), "best_eval_return", path);
  b.first_iteration = read_int64_attribute(ds.get(), "first_iteration", path);
  b.next_iteration = read_int64_attribute(ds.get(), "next_iteration", path);
  b.theta = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  if (b.iteration < -1 || (b.found() && values.empty()))
    throw RunLogFormatError(path, "dataset theta_best: best_iteration " + std::to_string(b.iteration) + " with " +
                                      std::to_string(values.size()) + " values");
  return b;
}

}  // namespace spsarl::io::detail
