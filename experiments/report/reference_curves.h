#pragma once
// Peers' published learning curves, read into the same CurveGroups as our runs so that one
// statistic serves both. The repository ships DrQ-v2's per-seed curves on the eight tasks in
// experiments/reference/drqv2.csv (default_reference_curves(); NOTICE names the source).
//
// Three layouts are read, told apart by their header:
//   ours (experiments/reference/*.csv):     agent,task,seed,env_step,episode_return
//   drq (denisyarats/drq/data/*.csv):        step,episode,episode_reward,env,seed,agent
//   DrQ-v2 (facebookresearch/drqv2/curves):  ,agent,task,seed,frame,episode_reward,hour
// "step" and "frame" are both env steps; one row is one evaluation of one seed. The agent column
// becomes the method label (DrQ, DrQ-v2) and task names are rewritten to ours.
#include <filesystem>
#include <string>
#include <vector>

#include "experiments/report/run_results.h"

namespace skipframe {

// Our spelling of a DeepMind Control task name: cartpole_swingup -> cartpole-swingup,
// ball_in_cup_catch and cup_catch -> ball_in_cup-catch, reach_duplo -> reach-duplo. The domain is
// everything before the first underscore except for the domains whose names have underscores
// (ball_in_cup, point_mass); a name that already has a dash is returned unchanged.
std::string normalize_task_name(const std::string& name);

// One CurveGroup per (agent, task) in the file, each marked `reference`, obs "pixels". A seed's
// coverage is its last evaluation plus its evaluation interval: these are finished runs, and
// their last evaluation falls one interval before the budget (DrQ-v2: 980k of 1M). Throws
// UsageError naming the file and the expected headers when it is neither layout.
std::vector<CurveGroup> load_reference_curves(const std::filesystem::path& csv);

// load_reference_curves for several files. When two files have the same agent on the same task
// (drq's PlaNet and Dreamer benchmarks are both "DrQ"), their labels get the file's stem:
// "DrQ (dmc_planet_bench)".
std::vector<CurveGroup> load_reference_files(const std::vector<std::filesystem::path>& csvs);

// The shipped peer curves (experiments/reference/drqv2.csv; SKIPFRAME_REFERENCE_DIR overrides the
// folder): what `plot --preset` draws when no --reference is given.
std::vector<std::filesystem::path> default_reference_curves();

// The files named by --reference values: each value is one file or several separated by commas.
std::vector<std::filesystem::path> reference_paths(const std::vector<std::string>& arguments);

}  // namespace skipframe
