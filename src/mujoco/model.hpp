// MuJoCo models from the embedded model files (cmake/SpsarlEmbedAssets.cmake): each is compiled
// once per process and shared read-only by every environment instance, which owns its mjData.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <string_view>

namespace spsarl::mujoco::detail {

/// The bytes of the embedded file `name` ("hopper.xml"), or an empty view.
std::string_view embedded_asset(std::string_view name);

/// The compiled model of the embedded file `name`. Throws std::runtime_error with MuJoCo's
/// message if it does not compile, std::invalid_argument if there is no such file.
std::shared_ptr<const mjModel> load_model(std::string_view name);

/// mjData owned by a unique_ptr.
struct DataDeleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

}  // namespace spsarl::mujoco::detail
