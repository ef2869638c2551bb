#pragma once
// Tasks by name. Adding a task: write envs/tasks/<task>.cpp with its factory and add one line to
// the table in task_registry.cpp.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "envs/task.h"

namespace skipframe {

std::vector<std::string> task_names();
// Throws a UsageError listing the known tasks when `name` is not one of them.
std::unique_ptr<Task> make_task(const std::string& name);

}  // namespace skipframe
