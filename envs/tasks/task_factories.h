#pragma once
// One factory per task, each defined in envs/tasks/<task>.cpp.
#include <memory>

#include "envs/task.h"

namespace skipframe {

std::unique_ptr<Task> make_cartpole_swingup();

}  // namespace skipframe
