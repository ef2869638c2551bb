#pragma once
// Results of finished or running trainings, read back from their run directories, and the
// statistics over seeds that `skipframe plot` and `skipframe report` show.
//
// A run directory holds config.toml (the fully resolved settings), eval.csv (one row per
// evaluation) and, once the run has finished, summary.json. Runs are grouped by task, method,
// variant, observation kind and action repeat; each group is a set of seed curves.
//
// Statistic at env step S (the rule the peers' numbers were computed with, "nearest eval <= target";
// docs/reproducing.md, "Where the peers' numbers come from"):
// every seed contributes its last evaluation at or before S; the statistic is the mean and the
// population standard deviation (divide by n, not n-1) of those values. A seed that has not yet
// covered S (a run still training) is left out, and `count` < `total` shows it.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agents/api/method_spec.h"
#include "envs/task_registry.h"

namespace skipframe {

// One evaluation: the mean return over its episodes, at an env step.
struct EvalPoint {
  std::int64_t env_step = 0;
  double episode_return = 0.0;
};

// One seed's learning curve, from our run directory or from a peer's CSV.
struct SeedCurve {
  std::int64_t seed = 0;
  std::vector<EvalPoint> points;  // sorted by env_step
  // The last env step this seed is known to have trained to: a statistic at a later step leaves
  // the seed out. A finished run covers its whole budget even when its last evaluation falls a
  // little short of it (DrQ-v2 evaluates at 980k of a 1M budget).
  std::int64_t covered_env_steps = 0;
  std::string source;  // the run directory or CSV file, for messages
};

// Seeds of one task and method that are averaged together.
struct CurveGroup {
  std::string task;     // our spelling: cartpole-swingup, ball_in_cup-catch, ...
  std::string method;   // sac_idm, ... or a peer's agent name (DrQ-v2)
  std::string variant;  // sweep label ("K=4"), empty when none
  std::string setting;  // the values of report --by's keys ("critic_lr=0.0001"), empty without --by
  std::vector<std::string> setting_values;  // those values alone, one per key ("unset" where not recorded)
  std::string obs;      // pixels | states
  int action_repeat = 0;  // 0 when unknown (peers' CSVs)
  bool reference = false;  // a peer's curve rather than one of our runs
  std::string label;    // what a legend or a table row shows; unique among the groups of a task
  std::vector<SeedCurve> seeds;
};

// One run directory, loaded.
struct RunResult {
  std::filesystem::path directory;
  std::string task;
  std::string method;
  std::string variant;
  std::string obs;
  std::int64_t seed = 0;
  int action_repeat = 0;
  std::map<std::string, std::string> settings;  // config.toml's every key, as Config::value_argument
  std::vector<EvalPoint> evaluations;        // sorted by env_step; empty before the first evaluation
  std::optional<std::int64_t> finished_env_steps;  // summary.json's env_steps, when the run has finished
};

// mean ± population std over `count` seeds, out of the group's `total`.
struct SeedStatistic {
  double mean = 0.0;
  double std = 0.0;
  int count = 0;  // seeds that contributed; 0 means there is no statistic
  int total = 0;  // seeds in the group
};

struct CurveStatistic {
  std::int64_t env_step = 0;
  SeedStatistic statistic;
};

// summary.json, which the trainer writes when a run has finished.
struct RunSummary {
  std::optional<std::int64_t> env_steps;
  std::optional<double> final_eval_return;
  double wall_s = 0.0;   // summed over the processes that trained the run, resumes included
  int threads = 0;       // its LibTorch threads; 0 where not recorded (runs older than the field)
  std::string machine;   // describe_machine() of where it finished; empty where not recorded
};

// A JSON file a run directory keeps (summary.json, probe files), read whole: its top-level object.
// UsageError naming the file when it cannot be read, is not JSON, or holds no object.
nlohmann::json read_json_object_file(const std::filesystem::path& file);

// std::nullopt when `file` does not exist; UsageError naming the file when it is not JSON or a
// field holds the wrong type.
std::optional<RunSummary> read_run_summary(const std::filesystem::path& file);

// True when `directory` holds both eval.csv and config.toml.
bool is_run_directory(const std::filesystem::path& directory);

// Run directories named by `paths` or found anywhere below them, each once, sorted. A run
// directory is not searched further. Throws UsageError when a path does not exist or holds no run.
std::vector<std::filesystem::path> find_run_directories(const std::vector<std::filesystem::path>& paths);

// Reads one run directory. Throws UsageError naming the file, line and value that is wrong.
RunResult load_run(const std::filesystem::path& directory);

// find_run_directories + load_run.
std::vector<RunResult> load_runs(const std::vector<std::filesystem::path>& paths);

// Groups runs into seed sets and gives each group its label: the method, then "(variant)", then
// "[obs]" when the runs mix pixels and states (unless the variant names it: "sac (states)"), then
// "K=<action repeat>" when groups that differ only in action repeat would otherwise share a label.
// Ordered by task, then method (see task_order and method_order), then variant, then setting.
//
// `by_keys` (report --by agent.critic_lr) also separates runs by those settings' values, which the
// label then names: "sac (critic_lr=0.0001)"; a run whose config.toml lacks the key (a binary older
// than it) has the value "unset". UsageError when no run has a key, with the nearest key named.
// Runs pooled in one group that differ in a setting that changes what is learned (agent.*, env.*,
// train.*, the buffers' capacities; not speed, logging or a states run's renderer) get one warning
// per label naming the keys, values and the --by to use. A key given twice counts once.
std::vector<CurveGroup> group_runs(const std::vector<RunResult>& runs, const std::vector<std::string>& by_keys = {});

// The order of --by values: "unset" first, then numbers by value (1e-05 before 0.001), then text in
// natural order; setting_less compares two groups' values key by key.
bool setting_value_less(const std::string& a, const std::string& b);
bool setting_less(const CurveGroup& a, const CurveGroup& b);

// The help of `report --by` and `plot --by`, which hand their keys to group_runs.
inline constexpr const char* kSeparateByHelp =
    "Also tell runs apart by this setting of their config.toml, repeatable (--by agent.critic_lr: \"sac "
    "(critic_lr=0.0001)\" and \"sac (critic_lr=0.001)\"); runs pooled as seeds of one method that differ in a "
    "setting get a warning naming it";

// True when one of the variant's words (runs of letters and digits, any case) is `obs`.
bool variant_names_obs(const std::string& variant, const std::string& obs);

// Tables order tasks and methods as their registries list them (task_order, method_order: the
// paper's order for the shipped ones); unknown names sort after the known ones, by name.

// Each seed's value at `env_step` under the rule in the header comment (seeds that have not
// covered the step, or have no evaluation at or before it, are left out), in seed order.
std::vector<double> seed_values_at(const CurveGroup& group, std::int64_t env_step);

// The statistic of seed_values_at.
SeedStatistic statistic_at(const CurveGroup& group, std::int64_t env_step);

// Each seed's last evaluation, whatever step it reached; seeds with no evaluation yet are left out.
SeedStatistic final_statistic(const CurveGroup& group);

// The env steps where some seed of `group` evaluated, up to `max_env_step` (inclusive).
std::set<std::int64_t> evaluation_steps(const CurveGroup& group, std::int64_t max_env_step);

// statistic_at at every step where some seed evaluated, up to `max_env_step` (inclusive); steps
// where no seed contributes are omitted.
std::vector<CurveStatistic> mean_curve(const CurveGroup& group, std::int64_t max_env_step);

// The greatest env step any seed of `group` evaluated at (0 when none has).
std::int64_t last_env_step(const CurveGroup& group);

}  // namespace skipframe
