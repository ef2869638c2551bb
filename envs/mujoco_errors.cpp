#include "envs/mujoco_errors.h"

#include <mujoco/mujoco.h>
#include <spdlog/spdlog.h>

#include <mutex>
#include <string>

namespace skipframe {
namespace {

void throw_mujoco_error(const char* message) { throw MujocoError(std::string("MuJoCo: ") + message); }

void log_mujoco_warning(const char* message) { spdlog::warn("MuJoCo: {}", message); }

}  // namespace

void install_mujoco_error_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throw_mujoco_error;
    mju_user_warning = log_mujoco_warning;
  });
}

}  // namespace skipframe
