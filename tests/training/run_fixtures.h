#pragma once
// Small, fast run configurations for the trainer's tests.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/util/config.h"

namespace skipframe::testing {

inline std::filesystem::path fresh_run_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("skipframe_training_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A CSV file's cells, row by row (header included), as text: the logs are compared cell by cell.
inline std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(slurp(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::istringstream cells_in(line);
    std::string cell;
    while (std::getline(cells_in, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

// Index of a CSV header's column; header.size() when it is absent.
inline std::size_t column_index(const std::vector<std::string>& header, const std::string& name) {
  return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
}

// A state run of cartpole-swingup on one thread, one eval episode: the base the state-based
// training tests add their budgets and network sizes to.
inline Config state_cartpole_run(const std::string& method, int seed, int env_steps, int eval_every) {
  Config config;
  config.set_string("run.task", "cartpole-swingup");
  config.set_string("run.method", method);
  config.set_string("run.obs", "states");
  config.set_int("run.seed", seed);
  config.set_int("run.env_steps", env_steps);
  config.set_int("run.eval_every", eval_every);
  config.set_int("run.eval_episodes", 1);
  config.set_int("run.threads", 1);
  return config;
}

// A pixel run of a few hundred env steps with small networks and frames: every code path of the
// method, at a fraction of the paper's cost.
inline Config tiny_pixel_run(const std::string& method, int seed = 1) {
  Config config;
  config.set_string("run.task", "cartpole-swingup");
  config.set_string("run.method", method);
  config.set_string("run.obs", "pixels");
  config.set_int("run.seed", seed);
  config.set_int("run.env_steps", 400);
  config.set_int("run.eval_every", 200);
  config.set_int("run.eval_episodes", 1);
  config.set_int("run.log_every", 100);
  config.set_int("env.render_size", 40);
  config.set_int("env.action_repeat", 8);
  config.set_int("train.seed_agent_steps", 16);
  config.set_int("train.batch_size", 8);
  config.set_int("buffer.d1_capacity", 1000);
  config.set_int("buffer.d2_capacity", 7000);
  config.set_int("agent.image_size", 36);
  config.set_int("agent.hidden_dim", 32);
  config.set_int("agent.conv_filters", 8);
  config.set_int("agent.feature_dim", 16);
  config.set_int("agent.idm_hidden_dim", 32);
  return config;
}

}  // namespace skipframe::testing
