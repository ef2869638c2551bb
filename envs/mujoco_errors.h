#pragma once
// MuJoCo's default error handler prints "Press Enter to exit", waits on stdin and calls exit(1): a
// batch job with a terminal attached hangs. These handlers turn errors into C++ exceptions and
// warnings into log lines. Installed once, process-wide, before any model is loaded.
#include <stdexcept>

namespace skipframe {

class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void install_mujoco_error_handlers();

}  // namespace skipframe
