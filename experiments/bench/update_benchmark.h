#pragma once
// The cost of full agent steps (one update on a D1 batch plus M extra critic updates, with their
// sampling and relabeling) on a filled replay store, as the trainer runs them, broken down by
// phase; the critic update alone; one action. Behind `skipframe bench update` and `bench costs`.
//
// The store is filled with whole episodes: pixel runs cycle a few hundred real frames of the task
// (experiments/bench/cycled_episode.h), state runs roll the task out with random actions. Any run
// setting can be changed with `overrides` (e.g. agent.idm_update=joint, train.extra_updates=2).
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace skipframe {

struct UpdateBenchmarkRequest {
  std::string task = "cheetah-run";
  std::string method = "sac";
  std::string obs = "pixels";
  int batch = 128;
  int threads = 1;
  int steps = 0;     // timed agent steps; 0 = 6 for pixels, 200 for states
  int warmup = 2;    // untimed agent steps first (allocations, oneDNN primitives)
  int episodes = 2;  // episodes in the store
  int profile = 0;   // critic updates run under the operator profiler (0 = none)
  bool profile_shapes = false;  // list the profiled operators by input sizes too
  bool rates = true;  // the critic update's GFLOP/s and the convolution ceilings (sac agents)
  std::vector<std::string> overrides;  // key=value run settings
};

// The report `bench update --json` prints: ms_per_agent_step, breakdown_ms by phase,
// critic_update_ms, act_ms, the sizes that were measured (batch, image_size, conv_filters,
// hidden_dim), and with `rates` the GFLOP/s figures. UsageError on bad input.
nlohmann::ordered_json measure_agent_steps(const UpdateBenchmarkRequest& request);

}  // namespace skipframe
