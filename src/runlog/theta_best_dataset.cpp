// The run log's theta_best dataset: θ_best in place, its attributes, and reading both back.
#include "theta_best_dataset.hpp"

#include <Eigen/Core>
#include <string>

#include "hdf5_util.hpp"

namespace spsarl::io::detail {
namespace {

constexpr const char* kName = "theta_best";
// Observation normalisation's statistics of θ_best's evaluation (BestTheta::observation_stats),
// beside it: absent for a run without normalisation.
constexpr const char* kStatsName = "theta_best_observation_stats";

// The dataset's length, or -1 if there is none.
std::int64_t stored_length(hid_t run, const char* name, const std::filesystem::path& path) {
  if (!has_link(run, name, path)) return -1;
  Handle ds = checked(H5Dopen2(run, name, H5P_DEFAULT), path, std::string("cannot open dataset ") + name);
  return static_cast<std::int64_t>(dataset_length(ds.get(), name, path));
}

void write_in_place(hid_t run, const char* name, const Eigen::VectorXd& v, const std::filesystem::path& path) {
  Handle ds = checked(H5Dopen2(run, name, H5P_DEFAULT), path, std::string("cannot open dataset ") + name);
  check(H5Dwrite(ds.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), path,
        std::string("cannot write dataset ") + name);
}

void write_attributes(hid_t ds, const BestTheta& b, const std::filesystem::path& path) {
  write_int64_attribute(ds, "best_iteration", b.found() ? b.iteration : -1, path);
  write_double_attribute(ds, "best_eval_return", b.eval_return, path);
  write_int64_attribute(ds, "first_iteration", b.first_iteration, path);
  write_int64_attribute(ds, "next_iteration", b.next_iteration, path);
}

// The statistics dataset after θ_best's values: created, resized, removed or written in place.
// Called between the flush that follows best_iteration = -1 (or a new theta_best) and the
// attributes, so a reader never pairs a θ_best with another iteration's statistics.
void write_stats(hid_t run, const BestTheta& b, bool rewrite, const std::filesystem::path& path) {
  const auto m = static_cast<std::int64_t>(b.found() ? b.observation_stats.size() : 0);
  const std::int64_t stored = stored_length(run, kStatsName, path);
  if (m == 0) {
    if (stored >= 0)
      check(H5Ldelete(run, kStatsName, H5P_DEFAULT), path, "cannot remove dataset theta_best_observation_stats");
  } else if (stored != m) {
    write_fixed_dataset(run, kStatsName, H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, b.observation_stats.data(),
                        static_cast<std::size_t>(m), path);
    describe_dataset(run, kStatsName, "count, observation units, squared observation units",
                     "observation normalisation in force for theta_best's evaluation episodes: count, the kept "
                     "components' means, their sums of squared deviations (env::ObservationStats)",
                     path);
  } else if (rewrite) {
    write_in_place(run, kStatsName, b.observation_stats, path);
  }
}

// Whether the statistics dataset differs in presence or length from what `b` needs.
bool stats_resized(hid_t run, const BestTheta& b, const std::filesystem::path& path) {
  const auto m = static_cast<std::int64_t>(b.found() ? b.observation_stats.size() : 0);
  const std::int64_t stored = stored_length(run, kStatsName, path);
  return m == 0 ? stored >= 0 : stored != m;
}

}  // namespace

void write_theta_best(hid_t run, const BestTheta& b, bool theta_changed, const std::function<void()>& flush,
                      const std::filesystem::path& path) {
  // Empty until an iteration had a non-NaN return: the preallocated values mean nothing yet.
  const auto n = b.found() ? static_cast<std::size_t>(b.theta.size()) : 0;
  const bool created = stored_length(run, kName, path) != static_cast<std::int64_t>(n);
  if (created) {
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
  } else if ((theta_changed && n > 0) || stats_resized(run, b, path)) {
    // Marked unfound on disk while the values change: a kill in between leaves no θ_best, never
    // a mixed one.
    Handle ds = checked(H5Dopen2(run, kName, H5P_DEFAULT), path, "cannot open dataset theta_best");
    write_int64_attribute(ds.get(), "best_iteration", -1, path);
    flush();
    if (theta_changed && n > 0) write_in_place(run, kName, b.theta, path);
  }
  write_stats(run, b, created || theta_changed, path);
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
  if (b.found() && has_link(run, kStatsName, path)) {
    const std::vector<double> stats = read_double_dataset(run, kStatsName, path);
    b.observation_stats = Eigen::Map<const Eigen::VectorXd>(stats.data(), static_cast<Eigen::Index>(stats.size()));
  }
  return b;
}

}  // namespace spsarl::io::detail
