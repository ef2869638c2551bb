// `skipframe env-info --task T [--json]`: a task's spec.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <nlohmann/json.hpp>

#include "envs/dmc_env.h"
#include "experiments/cli/commands.h"

namespace skipframe {

void add_env_info_command(CLI::App& app) {
  CLI::App* command = app.add_subcommand("env-info", "Print a task's dimensions, bounds and timing");
  auto task = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  command->add_option("--task", *task, "Task name (see `skipframe tasks`)")->required();
  command->add_flag("--json", *json, "Print one JSON object");
  command->callback([task, json] {
    const auto env = make_env(*task, EnvOptions{});
    const EnvSpec& spec = env->spec();
    nlohmann::ordered_json info;
    info["task"] = spec.task;
    info["obs_dim"] = spec.state_dim;
    info["action_dim"] = spec.action_dim;
    info["action_low"] = spec.action_low;
    info["action_high"] = spec.action_high;
    info["physics_timestep"] = spec.physics_timestep;
    info["n_sub_steps"] = spec.n_sub_steps;
    info["control_timestep"] = spec.control_timestep;
    info["episode_steps"] = spec.episode_steps;
    info["default_action_repeat"] = spec.default_action_repeat;
    info["camera"] = spec.camera;
    if (*json) {
      fmt::print("{}\n", info.dump());
    } else {
      for (const auto& [key, value] : info.items()) fmt::print("{:<22} {}\n", key, value.dump());
    }
  });
}

}  // namespace skipframe
