#pragma once
// Estimated cost of a training run, from a table of measured per-step costs
// (experiments/costs.toml: its header names the machine, the date and the commands).
//
// A run's time, at the table's thread count (1: so the estimate is CPU hours too):
//   seed phase  seed_agent_steps x env(K)
//   IDM         idm_pretrain_steps x idm_fit_ms x work        (relabelers with an IDM only)
//   training    train_agent_steps x (env(K) + (step_ms[method] + (M - 1) x extra_ms) x work)
//   evaluation  evaluations x episodes x (E / control_steps_per_s + ceil(E/K) x (render + act_ms x network work))
// with E the episode's env steps, env(K) = K / control_steps_per_s + R x render, R the frames
// rendered per agent step (pixels: K for methods that learn from skipped frames, which render
// every frame, 1 for the others; states: 0), render = (render_size / 100)^2 / render_frames_per_s
// of the run's render quality, and `work` the update's size relative to the measured one:
//   pixels  (batch / 128)^b x (image_size / 84)^2 x (conv_filters / 32)^2   (the convolutions)
//   states  (batch / 128)^b x (hidden_dim / 1024)^h                           (the MLPs)
// with b and h the table's batch_exponent and hidden_dim_exponent per kind below the measured
// sizes (1 and 2 where it has none, and above them: the arithmetic's; `bench costs` fits them from
// a second, smaller measurement, since small matrices run below the arithmetic's rate). Acting
// scales with the networks' part of `work` only (a batch of 1).
// with 128, 84, 32 and 1024 the sizes the table was measured at (its [measurement] batch,
// image_size, conv_filters, hidden_dim; these by default). step_ms is a whole agent step after the
// seed phase at M = 1 (acting and sampling included). Replay insertion (compression) is left out: microseconds per frame against
// milliseconds of rendering.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "core/util/config.h"
#include "agents/api/method_spec.h"
#include "agents/api/relabeler.h"
#include "core/trainer/trainer_settings.h"
#include "envs/env.h"

namespace skipframe {

struct TaskCost {
  double control_steps_per_s = 0.0;        // physics, one control step (its sub-steps) per env step
  double render_frames_per_s_default = 0.0;  // at 100x100, render_quality = default
  double render_frames_per_s_fast = 0.0;
  double frame_bytes = 30000.0;            // one 100x100 frame in the replay store, zstd with references
};

struct ObsCost {
  std::map<std::string, double> step_ms;   // by method
  double extra_ms = 0.0;                   // one more extra critic update (M beyond 1)
  double act_ms = 0.0;                     // one action (actor forward, batch 1)
  double idm_fit_ms = 0.0;                 // one IDM pre-training step
  double batch_exponent = 1.0;             // step cost ~ batch^batch_exponent
  double hidden_dim_exponent = 2.0;        // step cost ~ hidden_dim^hidden_dim_exponent (states)
};

// The sizes the update costs were measured at ([measurement]: batch, image_size, conv_filters,
// hidden_dim); a run's `work` is its own sizes relative to these.
struct MeasuredSizes {
  double batch = 128, image_size = 84, conv_filters = 32, hidden_dim = 1024;
};

struct CostTable {
  std::filesystem::path file;
  std::string machine, date;
  int threads = 1;
  MeasuredSizes sizes;
  std::map<std::string, TaskCost> tasks;
  ObsCost pixels, states;
};

// experiments/costs.toml: the project's table, one machine's.
std::filesystem::path shipped_cost_table_path();
// The shipped table, or the file SKIPFRAME_COST_TABLE names.
std::filesystem::path default_cost_table_path();
// UsageError naming the file and key when a value is missing or not a positive number.
CostTable load_cost_table(const std::filesystem::path& file);

struct RunCost {
  double seed_s = 0.0, idm_pretrain_s = 0.0, train_env_s = 0.0, update_s = 0.0, eval_s = 0.0;
  double memory_bytes = 0.0;  // peak resident memory, estimated: replay store + 1.5 GiB of process
  std::string basis;          // "measured", or how the update cost was estimated for an unmeasured method
  double total_s() const { return seed_s + idm_pretrain_s + train_env_s + update_s + eval_s; }
  // CPU hours: the table is measured on `threads` threads (1 by default).
  double cpu_hours(int table_threads) const { return total_s() * table_threads / 3600.0; }
};

// `settings` resolved (prepare_run), `config` the prepared config (for the agent's sizes), `spec`
// the task's. UsageError when the table lacks the task. A method the table has not measured (or a
// run whose [method] swapped a part of its named method) is estimated from the measured method
// nearest to it, scaled by its agent's cost next to SAC's; RunCost::basis says how.
RunCost estimate_run_cost(const TrainerSettings& settings, const Config& config, const EnvSpec& spec,
                          const MethodSpec& method, const RelabelerNeeds& needs, const CostTable& table);

// What is left of `full` once a run has reached `done_env_steps` (its checkpoint): the seed phase
// by the share of its env steps still to come (seed_agent_steps x K of them), the IDM pre-training
// unless the seed phase is over, training by the share of the post-seed env steps still to come,
// evaluation by the share of all env steps. Memory stays: the store fills up all the same.
RunCost remaining_run_cost(const RunCost& full, const TrainerSettings& settings, std::int64_t done_env_steps);

}  // namespace skipframe
