// The evaluation file of `spsarl evaluate --out` (schema: experiments/analysis/LOG_SCHEMA.md).
#include "spsarl/runlog/evaluation_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <system_error>
#include <type_traits>
#include <vector>

#include "file_lock.hpp"
#include "hdf5_util.hpp"
#include "spsarl/core/temp_file.hpp"
#include "spsarl/version.hpp"

namespace spsarl::io {
namespace {

using detail::check;
using detail::checked;
using detail::fail;
using detail::Handle;

constexpr std::int64_t kEvalSchemaVersion = 1;
constexpr const char* kSchemaAttribute = "spsarl_eval_schema_version";

[[noreturn]] void refuse(const std::filesystem::path& path, const std::string& why) {
  throw std::runtime_error("evaluation file " + path.string() + ": " + why);
}

// The HDF5 and lock helpers name their file a run log; this one is an evaluation file.
[[noreturn]] void refuse_as_evaluation_file(const std::filesystem::path& path, const RunLogError& e) {
  const std::string prefix = "run log " + e.path().string() + ": ";
  const std::string what = e.what();
  refuse(path, what.starts_with(prefix) ? what.substr(prefix.size()) : what);
}

// A rows × cols float64 (or int64) dataset from row-major data.
template <class T>
void write_matrix(hid_t loc, const std::string& name, const std::vector<T>& v, std::size_t cols,
                  const std::filesystem::path& path) {
  const hsize_t dims[2] = {cols == 0 ? 0 : v.size() / cols, cols};
  Handle space = checked(H5Screate_simple(2, dims, nullptr), path, "cannot create dataspace");
  const bool real = std::is_same_v<T, double>;
  Handle ds = checked(H5Dcreate2(loc, name.c_str(), real ? H5T_IEEE_F64LE : H5T_STD_I64LE, space.get(), H5P_DEFAULT,
                                 H5P_DEFAULT, H5P_DEFAULT),
                      path, "cannot create dataset '" + name + "'");
  if (!v.empty())
    check(H5Dwrite(ds.get(), real ? H5T_NATIVE_DOUBLE : H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()),
          path, "cannot write dataset '" + name + "'");
}

void write_trajectories(hid_t run, const EvaluationTrajectories& t, const std::filesystem::path& path) {
  Handle g = checked(H5Gcreate2(run, "trajectories", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                     "cannot create group trajectories");
  detail::write_fixed_dataset(g.get(), "offsets", H5T_NATIVE_INT64, H5T_STD_I64LE, t.offsets.data(), t.offsets.size(),
                              path);
  write_matrix(g.get(), "agent_inputs", t.agent_inputs, static_cast<std::size_t>(t.agent_dim), path);
  write_matrix(g.get(), "observations", t.observations, static_cast<std::size_t>(t.observation_dim), path);
  write_matrix(g.get(), "states", t.states, static_cast<std::size_t>(t.state_dim), path);
  write_matrix(g.get(), "actions", t.actions, static_cast<std::size_t>(t.action_dim), path);
  detail::write_fixed_dataset(g.get(), "rewards", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, t.rewards.data(), t.rewards.size(),
                              path);
}

void write_run(hid_t evaluations, const EvaluatedRun& r, const std::filesystem::path& path) {
  Handle g = checked(H5Gcreate2(evaluations, r.run.c_str(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                     "cannot create group /evaluations/" + r.run);
  const hid_t id = g.get();
  for (const auto& [key, value] : {std::pair{"run", &r.run},
                                   {"log", &r.log},
                                   {"method", &r.method},
                                   {"head", &r.head},
                                   {"env_id", &r.env_id},
                                   {"config_hash", &r.config_hash},
                                   {"training_status", &r.training_status}})
    detail::write_string_attribute(id, key, *value, path);
  detail::write_int64_attribute(id, "theta_iteration", r.theta_iteration, path);
  detail::write_int64_attribute(id, "max_episode_steps", r.max_episode_steps, path);
  if (r.best) {
    detail::write_int64_attribute(id, "best_iteration", r.best->iteration, path);
    detail::write_double_attribute(id, "best_eval_return", r.best->eval_return, path);
    detail::write_int64_attribute(id, "best_first_iteration", r.best->first_iteration, path);
    detail::write_int64_attribute(id, "best_next_iteration", r.best->next_iteration, path);
  }
  const ReturnStats& s = r.stats;
  for (const auto& [key, value] : {std::pair{"mean", s.mean},
                                   {"std", s.std},
                                   {"min", s.min},
                                   {"max", s.max},
                                   {"iqm", s.iqm},
                                   {"mean_length", s.mean_length}})
    detail::write_double_attribute(id, key, value, path);
  detail::write_int64_attribute(id, "steps", s.steps, path);
  detail::write_fixed_dataset(id, "returns", H5T_NATIVE_DOUBLE, H5T_IEEE_F64LE, r.returns.data(), r.returns.size(),
                              path);
  detail::write_fixed_dataset(id, "lengths", H5T_NATIVE_INT64, H5T_STD_I64LE, r.lengths.data(), r.lengths.size(), path);
  if (r.trajectories) write_trajectories(id, *r.trajectories, path);
}

void write_contents(hid_t file, const EvaluationInfo& info, const std::vector<EvaluatedRun>& runs,
                    const std::filesystem::path& path) {
  detail::write_int64_attribute(file, kSchemaAttribute, kEvalSchemaVersion, path);
  detail::write_string_attribute(file, "spsarl_version", kVersion, path);
  detail::write_string_attribute(file, "source", info.source, path);
  detail::write_string_attribute(file, "theta", info.theta, path);
  detail::write_string_attribute(file, "mode", info.mode, path);
  detail::write_uint64_attribute(file, "seed", info.seed, path);
  detail::write_int64_attribute(file, "episodes", info.episodes, path);
  std::string sets;
  for (const std::string& s : info.sets) sets += (sets.empty() ? "" : "\n") + s;
  detail::write_string_attribute(file, "sets", sets, path);
  Handle ev = checked(H5Gcreate2(file, "evaluations", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), path,
                      "cannot create group /evaluations");
  for (const EvaluatedRun& r : runs) write_run(ev.get(), r, path);
}

}  // namespace

bool is_evaluation_file(const std::filesystem::path& path) {
  detail::silence_hdf5_errors();
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  Handle f(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!f.valid()) {
    H5Eclear2(H5E_DEFAULT);
    return false;
  }
  const htri_t has = H5Aexists(f.get(), kSchemaAttribute);
  H5Eclear2(H5E_DEFAULT);
  return has > 0;
}

void check_evaluation_output(const std::filesystem::path& path, bool overwrite) {
  detail::silence_hdf5_errors();
  std::error_code ec;
  const auto type = std::filesystem::symlink_status(path, ec).type();
  if (type == std::filesystem::file_type::not_found) {
    const std::filesystem::path parent = path.has_parent_path() ? path.parent_path() : ".";
    if (!std::filesystem::is_directory(parent, ec))
      refuse(path, "its directory " + parent.string() + " does not exist");
    return;
  }
  if (!overwrite) refuse(path, "file exists; pass --overwrite to replace an earlier evaluation file");
  if (type != std::filesystem::file_type::regular)
    refuse(path, "exists and is not a regular file; refusing to replace it");
  if (!is_evaluation_file(path))
    refuse(path,
           "exists and is not an spsarl evaluation file (a run log?); --overwrite replaces only "
           "those");
  try {
    detail::require_not_open_elsewhere(path);
  } catch (const RunLogError& e) {
    refuse_as_evaluation_file(path, e);
  }
}

namespace {

// The finished file's bytes: HDF5 builds it in memory (the core driver, no backing store), so a
// full disk or an I/O error meets our own write() below, never HDF5's: HDF5 1.10 crashes at exit
// (H5F__close_cb) after a file it wrote to disk failed to flush or close.
std::vector<unsigned char> file_image(const std::filesystem::path& path, const EvaluationInfo& info,
                                      const std::vector<EvaluatedRun>& runs) {
  Handle fapl = checked(H5Pcreate(H5P_FILE_ACCESS), path, "cannot create file access properties");
  check(H5Pset_fapl_core(fapl.get(), std::size_t{1} << 20, 0), path, "cannot select the in-memory driver");
  Handle f = checked(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, fapl.get()), path, "cannot create file");
  write_contents(f.get(), info, runs, path);
  check(H5Fflush(f.get(), H5F_SCOPE_LOCAL), path, "cannot flush file");
  const ssize_t size = H5Fget_file_image(f.get(), nullptr, 0);
  if (size < 0) fail(path, "cannot size the file image");
  std::vector<unsigned char> image(static_cast<std::size_t>(size));
  if (H5Fget_file_image(f.get(), image.data(), image.size()) != size) fail(path, "cannot copy the file image");
  if (!f.reset()) refuse(path, "cannot close file");
  return image;
}

// Writes `image` to a new file `tmp` and fsyncs it; errno on failure (the file is then removed).
int write_new_file(const std::filesystem::path& tmp, const std::vector<unsigned char>& image) noexcept {
  const int fd = create_temp_file(tmp);
  if (fd < 0) return -fd;
  int e = 0;
  for (std::size_t done = 0; done < image.size() && e == 0;) {
    const ssize_t n = ::write(fd, image.data() + done, image.size() - done);
    if (n > 0)
      done += static_cast<std::size_t>(n);
    else if (n < 0 && errno != EINTR)
      e = errno;
    else if (n == 0)
      e = EIO;
  }
  if (e == 0 && ::fsync(fd) != 0) e = errno;  // ENOSPC and EIO surface here, not after the move
  if (::close(fd) != 0 && e == 0) e = errno;
  if (e != 0) ::unlink(tmp.c_str());
  return e;
}

}  // namespace

void write_evaluation_file(const std::filesystem::path& path, const EvaluationInfo& info,
                           const std::vector<EvaluatedRun>& runs, bool overwrite) {
  check_evaluation_output(path, overwrite);
  std::vector<unsigned char> image;
  try {
    image = file_image(path, info, runs);
  } catch (const RunLogError& e) {
    refuse_as_evaluation_file(path, e);
  }
  // The `.new.<pid>` files of earlier runs into this name killed before their clean-up (kill -9).
  (void)remove_stale_pid_temps(path, ".new.");
  const std::filesystem::path tmp = pid_temp_path(path, ".new.");
  std::error_code ec;
  if (const int e = write_new_file(tmp, image); e != 0)
    refuse(path, std::string("cannot write file: ") + std::strerror(e));
  // Without --overwrite, a file that appeared since the check is never clobbered.
  const int e = overwrite ? (::rename(tmp.c_str(), path.c_str()) == 0 ? 0 : errno) : detail::move_no_clobber(tmp, path);
  if (e != 0) {
    std::filesystem::remove(tmp, ec);
    refuse(path, std::string("cannot move the finished file into place: ") + std::strerror(e));
  }
  detail::sync_parent_directory(path);
}

}  // namespace spsarl::io
