#include "envs/task_registry.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "core/errors.h"
#include "envs/tasks/task_factories.h"

namespace skipframe {
namespace {

struct TaskEntry {
  const char* name;
  std::unique_ptr<Task> (*make)();
};

// The suite, in the order `skipframe tasks` lists it.
const std::vector<TaskEntry>& registry() {
  static const std::vector<TaskEntry> entries = {
      {"cheetah-run", make_cheetah_run},
      {"cartpole-swingup", make_cartpole_swingup},
      {"ball_in_cup-catch", make_ball_in_cup_catch},
      {"reacher-easy", make_reacher_easy},
      {"hopper-hop", make_hopper_hop},
      {"walker-walk", make_walker_walk},
      {"finger-spin", make_finger_spin},
      {"reach-duplo", make_reach_duplo},
  };
  return entries;
}

}  // namespace

std::vector<std::string> task_names() {
  std::vector<std::string> names;
  for (const TaskEntry& entry : registry()) names.emplace_back(entry.name);
  return names;
}

std::unique_ptr<Task> make_task(const std::string& name) {
  for (const TaskEntry& entry : registry()) {
    if (name == entry.name) return entry.make();
  }
  usage_error("task '{}' is not one of: {}", name, fmt::join(task_names(), ", "));
}

}  // namespace skipframe
