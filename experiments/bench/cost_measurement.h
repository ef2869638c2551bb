#pragma once
// A cost table (experiments/sweep/cost_model.h) measured on the machine at hand, behind `skipframe bench
// costs`: the shipped experiments/costs.toml holds one machine's costs, and on another the
// estimates of `presets` and the --time of `sweep --slurm` are off by the machines' ratio (2-3x
// between the VMs of docs/benchmarks.md, "A slower machine").
//
// Measured here: every task's physics and 100x100 render rates, at both render settings
// (experiments/bench/env_benchmark.h); every method's agent step after the seed phase, from pixels and
// from states, on one task (experiments/bench/update_benchmark.h); the critic update alone (extra_ms),
// the IDM step (idm_fit_ms, from sac_idm's) and one action (act_ms, from sac's). Taken from the
// base table unchanged: frame_bytes, the replay store's compressed bytes per frame, which the
// machine does not change.
#include <functional>
#include <string>
#include <vector>

#include "experiments/sweep/cost_model.h"

namespace skipframe {

struct CostMeasurementOptions {
  std::vector<std::string> tasks;  // empty: every task of the base table
  int frames = 300;                // renders per task and render setting
  std::string update_task = "cheetah-run";  // the task whose frames and action size the updates use
  int batch = 128;
  int threads = 1;
  int steps = 0;   // timed agent steps per method, both kinds (0: pixel_steps and state_steps)
  int pixel_steps = 6, state_steps = 200;
  int warmup = 2;  // untimed agent steps first
  std::vector<std::string> overrides;  // key=value run settings for the updates (agent sizes...)
  std::function<void(const std::string&)> progress;  // one line per measurement, when set
};

// The exponent p of cost ~ size^p through two measurements (full_ms at full_size, small_ms at
// small_size), clamped to [0.3, 2.5]; `arithmetic` when the two cannot give one (the smaller not
// faster, or not finite).
double fitted_size_exponent(double full_ms, double full_size, double small_ms, double small_size, double arithmetic);

// A table in 1-3 minutes instead of 5-9 (2-core VMs), for the estimates when none was measured on this
// machine yet (experiments/bench/machine_cost_table.h): 40 frames per task and setting, 3 pixel and
// 60 state agent steps per method after 1 untimed one.
CostMeasurementOptions quick_cost_measurement_options();

// The measured table; its methods are the base table's, its tasks `options.tasks` (or the base's).
// UsageError naming the option and what is allowed for a task the base table lacks or a bad size.
CostTable measure_cost_table(const CostTable& base, const CostMeasurementOptions& options);

// A measured number as the table writes it: four significant digits, no exponent for rates of
// 1000 and more (physics steps/s).
std::string cost_number_text(double value);

// The table as TOML that load_cost_table reads back, with a header naming the machine, the date,
// the commit and `command` (the command line that measured it).
std::string format_cost_table(const CostTable& table, const std::string& command, const std::string& commit);

}  // namespace skipframe
