#pragma once
// Hand-made run directories in the trainer's format (config.toml, eval.csv, summary.json) for the
// results tests, so they never depend on a real training.
#include <fmt/format.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace skipframe::testing {

struct FakeRun {
  std::string task = "cartpole-swingup";
  std::string method = "sac";
  std::string obs = "pixels";
  std::int64_t seed = 1;
  int action_repeat = 8;
  std::string variant;  // empty: no run.variant key at all
  std::vector<std::pair<std::int64_t, double>> evaluations;  // (env_step, episode_return_mean)
  std::int64_t finished_env_steps = -1;  // >= 0 writes summary.json
  std::string extra_toml;  // appended to config.toml as it stands ("[agent]\ncritic_lr = 1e-4\n")
};

inline void write_fake_run(const std::filesystem::path& dir, const FakeRun& run) {
  std::filesystem::create_directories(dir);
  std::ofstream config(dir / "config.toml");
  config << "[run]\n"
         << fmt::format("task = \"{}\"\nmethod = \"{}\"\nobs = \"{}\"\nseed = {}\n", run.task, run.method, run.obs,
                        run.seed);
  if (!run.variant.empty()) config << fmt::format("variant = \"{}\"\n", run.variant);
  config << fmt::format("\n[env]\naction_repeat = {}\n", run.action_repeat) << run.extra_toml;
  std::ofstream eval(dir / "eval.csv");
  eval << "env_step,episode_return_mean,episode_return_std,episode_return_min,episode_return_max,wall_s,updates\n";
  for (const auto& [step, value] : run.evaluations) {
    eval << fmt::format("{},{},1.5,{},{},{},{}\n", step, value, value - 2, value + 2, step / 1000.0, step / 8);
  }
  if (run.finished_env_steps >= 0) {
    std::ofstream(dir / "summary.json") << fmt::format(
        "{{\"final_eval_return\": {}, \"best_eval_return\": {}, \"env_steps\": {}, \"wall_s\": 12.5, "
        "\"version\": \"0.1.0\", \"commit\": \"abc1234\"}}\n",
        run.evaluations.empty() ? 0.0 : run.evaluations.back().second, 0.0, run.finished_env_steps);
  }
}

}  // namespace skipframe::testing
