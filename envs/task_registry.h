#pragma once
// Tasks by name. A task is one file in envs/tasks/ that defines its Task and registers it with
// one line: `static const TaskRegistration registration{"cheetah-run", make, order};`.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/util/name_registry.h"
#include "envs/task.h"

namespace skipframe {

using TaskFactory = std::function<std::unique_ptr<Task>()>;

// Registers at static initialisation; `order` places it in listings (the suite's order for the
// shipped tasks; kUnorderedEntry follows them, by name).
struct TaskRegistration {
  TaskRegistration(const std::string& name, TaskFactory make, int order = kUnorderedEntry);
};

std::vector<std::string> task_names();
// Position of a task in task_names() (unknown tasks sort last), for tables.
int task_order(const std::string& name);
// Throws a UsageError naming the nearest known task when `name` is not one of them.
std::unique_ptr<Task> make_task(const std::string& name);

}  // namespace skipframe
