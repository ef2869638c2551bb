// `skipframe tasks`: one line per task.
#include <fmt/format.h>

#include "envs/dmc_env.h"
#include "envs/task_registry.h"
#include "experiments/cli/commands.h"

namespace skipframe {

void add_tasks_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("tasks", "List the tasks, one line each");
  command->callback([] {
    fmt::print("{:<20} {:>7} {:>7} {:>6} {:>3}  {}\n", "task", "actions", "states", "steps", "K", "description");
    for (const std::string& name : task_names()) {
      const auto env = make_env(name, EnvOptions{});
      const EnvSpec& spec = env->spec();
      fmt::print("{:<20} {:>7} {:>7} {:>6} {:>3}  {}\n", name, spec.action_dim, spec.state_dim, spec.episode_steps,
                 spec.default_action_repeat, env->task().info().description);
    }
  });
}

}  // namespace skipframe
