#include "envs/task_registry.h"

namespace skipframe {
namespace {

NameRegistry<TaskFactory>& registry() {
  static NameRegistry<TaskFactory> tasks("task");
  return tasks;
}

}  // namespace

TaskRegistration::TaskRegistration(const std::string& name, TaskFactory make, int order) {
  registry().add(name, std::move(make), order);
}

std::vector<std::string> task_names() { return registry().names(); }

int task_order(const std::string& name) { return registry().position(name); }

std::unique_ptr<Task> make_task(const std::string& name) { return registry().find(name)(); }

}  // namespace skipframe
