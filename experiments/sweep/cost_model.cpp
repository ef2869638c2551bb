#include "experiments/sweep/cost_model.h"

#include "agents/api/agent_registry.h"
#include "agents/api/relabeler_registry.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "buffers/replay_options.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

double positive(const Config& config, const std::string& key, const std::filesystem::path& file) {
  if (!config.contains(key)) usage_error("{}: '{}' is missing", file.string(), key);
  const double value = config.get_double(key);
  if (!(value > 0.0)) usage_error("{}: '{}' = {} must be a positive number", file.string(), key, value);
  return value;
}

ObsCost read_obs(const Config& config, const std::string& obs, const std::filesystem::path& file) {
  ObsCost cost;
  const std::string prefix = "update." + obs + ".";
  for (const std::string& key : config.keys()) {
    if (key.rfind(prefix + "step_ms.", 0) == 0) {
      cost.step_ms[key.substr(prefix.size() + 8)] = positive(config, key, file);
    }
  }
  cost.extra_ms = positive(config, prefix + "extra_ms", file);
  cost.act_ms = positive(config, prefix + "act_ms", file);
  cost.idm_fit_ms = positive(config, prefix + "idm_fit_ms", file);
  if (config.contains(prefix + "batch_exponent")) cost.batch_exponent = positive(config, prefix + "batch_exponent", file);
  if (config.contains(prefix + "hidden_dim_exponent")) {
    cost.hidden_dim_exponent = positive(config, prefix + "hidden_dim_exponent", file);
  }
  return cost;
}

double ratio_squared(double value, double reference) { return (value / reference) * (value / reference); }
// (value / reference)^exponent below the measured size, where the fitted exponent was measured;
// the arithmetic's exponent above it.
double ratio_power(double value, double reference, double fitted, double arithmetic) {
  return std::pow(value / reference, value < reference ? fitted : arithmetic);
}

}  // namespace

std::filesystem::path shipped_cost_table_path() {
  return std::filesystem::path(SKIPFRAME_SOURCE_DIR) / "experiments" / "costs.toml";
}

std::filesystem::path default_cost_table_path() {
  const char* override_file = std::getenv("SKIPFRAME_COST_TABLE");
  return override_file != nullptr ? std::filesystem::path(override_file) : shipped_cost_table_path();
}

CostTable load_cost_table(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) usage_error("cost table {} does not exist", file.string());
  const Config config = Config::load_file(file);
  CostTable table;
  table.file = file;
  table.machine = config.get_string("measurement.machine", "");
  table.date = config.get_string("measurement.date", "");
  table.threads = static_cast<int>(config.get_int("measurement.threads", 1));
  const MeasuredSizes defaults;
  auto size = [&](const std::string& key, double fallback) {
    return config.contains(key) ? positive(config, key, file) : fallback;
  };
  table.sizes.batch = size("measurement.batch", defaults.batch);
  table.sizes.image_size = size("measurement.image_size", defaults.image_size);
  table.sizes.conv_filters = size("measurement.conv_filters", defaults.conv_filters);
  table.sizes.hidden_dim = size("measurement.hidden_dim", defaults.hidden_dim);
  std::vector<std::string> tasks;
  for (const std::string& key : config.keys()) {
    if (key.rfind("task.", 0) != 0) continue;
    const std::string name = key.substr(5, key.find('.', 5) - 5);
    if (tasks.empty() || tasks.back() != name) tasks.push_back(name);
  }
  for (const std::string& name : tasks) {
    const std::string prefix = "task." + name + ".";
    TaskCost cost;
    cost.control_steps_per_s = positive(config, prefix + "control_steps_per_s", file);
    cost.render_frames_per_s_default = positive(config, prefix + "render_frames_per_s.default", file);
    cost.render_frames_per_s_fast = positive(config, prefix + "render_frames_per_s.fast", file);
    cost.frame_bytes = positive(config, prefix + "frame_bytes", file);
    table.tasks[name] = cost;
  }
  table.pixels = read_obs(config, "pixels", file);
  table.states = read_obs(config, "states", file);
  return table;
}

namespace {

// An agent step's update time for a method the table may not have measured: its own measurement
// when `method` is the registered method of that name, else that of the measured method nearest to
// it by the registries (the same relabeler on SAC, then a relabeler with the same needs on SAC,
// then SAC with no relabeler), scaled by its agent's cost next to SAC's. Never fails: the basis
// says what the estimate is.
double step_ms_for(const MethodSpec& method, const RelabelerNeeds& needs, const ObsCost& obs, std::string& basis) {
  const std::vector<std::string> names = method_names();
  const bool registered = std::find(names.begin(), names.end(), method.name) != names.end();
  const MethodSpec* named = registered ? &find_method(method.name) : nullptr;
  const bool as_registered = named != nullptr && named->agent == method.agent &&
                             named->augmentation == method.augmentation && named->relabeler == method.relabeler;
  const auto measured = obs.step_ms.find(method.name);
  if (as_registered && measured != obs.step_ms.end()) {
    basis = "measured";
    return measured->second;
  }
  const std::vector<std::string> agents = agent_names();
  const double factor = std::find(agents.begin(), agents.end(), method.agent) != agents.end()
                            ? find_agent(method.agent).cost_relative_to_sac
                            : 1.0;
  const std::string base_agent = agents.empty() ? std::string() : agents.front();  // the listing's first: SAC
  const auto same_needs = [&](const std::string& relabeler) {
    const RelabelerNeeds other = relabeler_needs(relabeler);
    return other.skipped_frames == needs.skipped_frames && other.inverse_dynamics == needs.inverse_dynamics &&
           other.physics_states == needs.physics_states;
  };
  std::vector<std::string> candidates;
  for (const MethodSpec& other : method_specs()) {
    if (other.agent == base_agent && other.relabeler == method.relabeler) candidates.push_back(other.name);
  }
  for (const MethodSpec& other : method_specs()) {
    if (other.agent == base_agent && same_needs(other.relabeler)) candidates.push_back(other.name);
  }
  for (const MethodSpec& other : method_specs()) {
    if (other.agent == base_agent) candidates.push_back(other.name);
  }
  for (const std::string& name : candidates) {
    const auto found = obs.step_ms.find(name);
    if (found == obs.step_ms.end()) continue;
    basis = fmt::format("estimated: {}'s measured cost x {} for agent {}", name, factor, method.agent);
    return found->second * factor;
  }
  double total = 0.0;
  for (const auto& [name, ms] : obs.step_ms) total += ms;
  basis = "estimated: the mean of the measured methods";
  return obs.step_ms.empty() ? 0.0 : total / static_cast<double>(obs.step_ms.size()) * factor;
}

}  // namespace

RunCost estimate_run_cost(const TrainerSettings& s, const Config& config, const EnvSpec& spec, const MethodSpec& method,
                          const RelabelerNeeds& needs, const CostTable& table) {
  const bool uses_skipped_frames = needs.skipped_frames;
  const bool needs_inverse_dynamics = needs.inverse_dynamics;
  const auto task = table.tasks.find(s.task);
  if (task == table.tasks.end()) {
    usage_error("{} has no measured cost for task {} (add a [task.{}] table)", table.file.string(), s.task, s.task);
  }
  const bool pixels = s.obs == "pixels";
  const ObsCost& obs = pixels ? table.pixels : table.states;
  RunCost cost;
  const double step_ms = step_ms_for(method, needs, obs, cost.basis);
  const MeasuredSizes& measured = table.sizes;
  const double batch_work = ratio_power(s.batch_size, measured.batch, obs.batch_exponent, 1.0);
  // The networks' size alone: acting is a batch of 1 whatever the training batch.
  const double network_work =
      pixels ? ratio_squared(config.get_double("agent.image_size", 84), measured.image_size) *
                   ratio_squared(config.get_double("agent.conv_filters", 32), measured.conv_filters)
             : ratio_power(config.get_double("agent.hidden_dim", 1024), measured.hidden_dim, obs.hidden_dim_exponent, 2.0);
  const double work = batch_work * network_work;

  const int k = s.action_repeat;
  const int episode = spec.episode_steps;
  const double render_fps =
      s.render_quality == "fast" ? task->second.render_frames_per_s_fast : task->second.render_frames_per_s_default;
  const double render_s = pixels ? ratio_squared(s.render_size, 100) / render_fps : 0.0;
  const double physics_s = 1.0 / task->second.control_steps_per_s;
  const double renders_per_step = pixels ? (uses_skipped_frames ? k : 1) : 0;
  const double env_per_agent_step = k * physics_s + renders_per_step * render_s;

  // Agent steps: an episode of E env steps takes ceil(E/K) of them (the last may be short).
  const double steps_per_episode = std::ceil(static_cast<double>(episode) / k);
  const double agent_steps = std::ceil(s.env_steps * steps_per_episode / episode);
  const double seed_steps = std::min<double>(s.seed_agent_steps, agent_steps);
  const double train_steps = agent_steps - seed_steps;

  cost.seed_s = seed_steps * env_per_agent_step;
  if (needs_inverse_dynamics && train_steps > 0) cost.idm_pretrain_s = s.idm_pretrain_steps * obs.idm_fit_ms * work / 1e3;
  cost.train_env_s = train_steps * env_per_agent_step;
  cost.update_s = train_steps * (step_ms + (s.extra_updates - 1) * obs.extra_ms) * work / 1e3;
  const double evaluations =
      1 + s.env_steps / s.eval_every + (s.env_steps % s.eval_every != 0 ? 1 : 0);
  cost.eval_s = evaluations * s.eval_episodes *
                (episode * physics_s + steps_per_episode * (render_s + obs.act_ms * network_work / 1e3));

  // Memory: the replay store full (or as full as the budget gets it), plus the process.
  ReplayOptions replay = replay_options_for(spec, k);
  replay.frame_stack = s.frame_stack;
  replay.d1_capacity = std::min<std::int64_t>(s.d1_capacity, static_cast<std::int64_t>(agent_steps));
  replay.d2_capacity = std::min<std::int64_t>(s.d2_capacity, static_cast<std::int64_t>(agent_steps) * (k - 1));
  replay.store_skipped_frames = uses_skipped_frames || s.skipped_frames == "store";
  const double frames = static_cast<double>(estimated_live_frames(replay, episode));
  const double frame_bytes = pixels ? (s.compression == "none"  ? 3.0 * s.render_size * s.render_size
                                       : s.compression == "lz4" ? 2.0 * task->second.frame_bytes
                                                                : task->second.frame_bytes) *
                                          ratio_squared(s.render_size, 100)
                                    : 4.0 * spec.state_dim;
  // The simulator states kept with every frame (the probe's, the oracle's): float64 each.
  const double physics_bytes = s.physics || needs.physics_states ? 8.0 * spec.physics_state_dim : 0.0;
  cost.memory_bytes = frames * (frame_bytes + physics_bytes) + 1.5 * (1 << 30);
  return cost;
}

RunCost remaining_run_cost(const RunCost& full, const TrainerSettings& s, std::int64_t done_env_steps) {
  const double total = static_cast<double>(s.env_steps);
  const double seed = std::min(total, static_cast<double>(s.seed_agent_steps) * s.action_repeat);
  const double done = std::clamp(static_cast<double>(done_env_steps), 0.0, total);
  auto share_left = [](double from, double to, double at) {  // of the span [from, to] still ahead of `at`
    return to > from ? std::clamp((to - std::max(at, from)) / (to - from), 0.0, 1.0) : 0.0;
  };
  RunCost left = full;
  left.seed_s = full.seed_s * share_left(0.0, seed, done);
  left.idm_pretrain_s = done >= seed ? 0.0 : full.idm_pretrain_s;  // runs at the seed phase's last step
  const double training = share_left(seed, total, done);
  left.train_env_s = full.train_env_s * training;
  left.update_s = full.update_s * training;
  left.eval_s = full.eval_s * share_left(0.0, total, done);
  return left;
}

}  // namespace skipframe
