// Compiling the embedded model files through MuJoCo's virtual file system.
#include "model.hpp"

#include <cstring>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>

namespace spsarl::mujoco::detail {

std::shared_ptr<const mjModel> load_model(std::string_view name) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const mjModel>, std::less<>> cache;
  const std::lock_guard lock(mutex);
  if (const auto it = cache.find(name); it != cache.end()) return it->second;
  const std::string_view xml = embedded_asset(name);
  if (xml.empty()) throw std::invalid_argument("mujoco: no embedded model file '" + std::string(name) + "'");
  // mjVFS holds 2000 file names of 1000 bytes: far too large for the stack.
  const auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const std::string file(name);
  if (mj_makeEmptyFileVFS(vfs.get(), file.c_str(), static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("mujoco: cannot make the virtual file " + file);
  std::memcpy(vfs->filedata[vfs->nfile - 1], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(file.c_str(), vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw std::runtime_error("mujoco: " + file + " does not compile: " + error);
  std::shared_ptr<const mjModel> model(m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
  cache.emplace(file, model);
  return model;
}

}  // namespace spsarl::mujoco::detail
