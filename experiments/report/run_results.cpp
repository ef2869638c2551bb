#include "experiments/report/run_results.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <tuple>

#include <fmt/ranges.h>

#include "core/util/config.h"
#include "core/util/csv_table.h"
#include "core/util/errors.h"
#include "core/util/nearest_name.h"

namespace skipframe {
namespace {

namespace fs = std::filesystem;

// "K=2" before "K=10": digit runs compare as numbers, so sweep labels sort the way they were swept.
bool natural_less(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t i_end = i, j_end = j;
      while (i_end < a.size() && std::isdigit(static_cast<unsigned char>(a[i_end]))) ++i_end;
      while (j_end < b.size() && std::isdigit(static_cast<unsigned char>(b[j_end]))) ++j_end;
      const std::string digits_a = a.substr(i, i_end - i), digits_b = b.substr(j, j_end - j);
      const auto strip = [](const std::string& s) { return s.substr(std::min(s.find_first_not_of('0'), s.size())); };
      const std::string na = strip(digits_a), nb = strip(digits_b);
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = i_end;
      j = j_end;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) usage_error("cannot read {}", path.string());
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<EvalPoint> read_evaluations(const fs::path& file) {
  CsvTable table = CsvTable::read(file);
  const std::size_t step_column = table.column("env_step");
  const std::size_t return_column = table.column("episode_return_mean");
  const auto parse_row = [&](std::size_t row) {
    const std::int64_t step = table.integer(row, step_column);
    if (step < 0) usage_error("{}:{}: env_step = {} is negative", file.string(), table.line_of(row), step);
    return EvalPoint{step, table.number(row, return_column)};
  };
  // The trainer appends a line per evaluation; reading while it writes can catch the last line
  // half-written. Such a line (no newline yet) is skipped rather than failing the whole report.
  if (table.last_row_unterminated()) {
    const std::size_t last = table.row_count() - 1;
    bool complete = table.row_has_every_field(last);
    try {
      if (complete) parse_row(last);
    } catch (const UsageError&) {
      complete = false;
    }
    if (!complete) {
      spdlog::warn("{}: ignoring the unfinished last line {}", file.string(), table.line_of(last));
      table.drop_last_row();
    }
  }
  std::vector<EvalPoint> points;
  points.reserve(table.row_count());
  for (std::size_t row = 0; row < table.row_count(); ++row) {
    // An evaluation of no episode (run.eval_episodes = 0) recorded no return: nothing to show.
    if (table.text(row, return_column) == "nan") continue;
    points.push_back(parse_row(row));
  }
  std::stable_sort(points.begin(), points.end(),
                   [](const EvalPoint& a, const EvalPoint& b) { return a.env_step < b.env_step; });
  return points;
}

// Finds the evaluation a seed contributes at `env_step`: its last one at or before the step.
const EvalPoint* last_point_at_or_before(const SeedCurve& seed, std::int64_t env_step) {
  const auto after = std::upper_bound(seed.points.begin(), seed.points.end(), env_step,
                                      [](std::int64_t step, const EvalPoint& point) { return step < point.env_step; });
  if (after == seed.points.begin()) return nullptr;
  return &*(after - 1);
}

SeedStatistic statistic_of(const std::vector<double>& values, int total) {
  SeedStatistic statistic;
  statistic.total = total;
  statistic.count = static_cast<int>(values.size());
  if (values.empty()) return statistic;
  double sum = 0.0;
  for (double value : values) sum += value;
  statistic.mean = sum / static_cast<double>(values.size());
  double squares = 0.0;
  for (double value : values) squares += (value - statistic.mean) * (value - statistic.mean);
  // Population std, as the peers' numbers were computed (docs/reproducing.md, "Where the peers'
  // numbers come from").
  statistic.std = std::sqrt(squares / static_cast<double>(values.size()));
  return statistic;
}

}  // namespace

bool variant_names_obs(const std::string& variant, const std::string& obs) {
  std::string word;
  for (std::size_t i = 0; i <= variant.size(); ++i) {
    const bool letter = i < variant.size() && std::isalnum(static_cast<unsigned char>(variant[i]));
    if (letter) {
      word += static_cast<char>(std::tolower(static_cast<unsigned char>(variant[i])));
      continue;
    }
    if (!word.empty() && word == obs) return true;
    word.clear();
  }
  return false;
}

bool is_run_directory(const fs::path& directory) {
  std::error_code error;
  return fs::is_regular_file(directory / "eval.csv", error) && fs::is_regular_file(directory / "config.toml", error);
}

std::vector<fs::path> find_run_directories(const std::vector<fs::path>& paths) {
  std::vector<fs::path> found;
  for (const fs::path& path : paths) {
    std::error_code error;
    if (!fs::exists(path, error)) usage_error("{}: no such file or directory", path.string());
    if (fs::is_regular_file(path, error)) {
      // `skipframe report runs/x/eval.csv` means the run it belongs to.
      const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
      if (is_run_directory(parent)) {
        found.push_back(parent);
        continue;
      }
      usage_error("{} is a file: expected a run directory (with eval.csv and config.toml) or a folder of runs{}",
                  path.string(), path.extension() == ".csv" ? " (a peer's score file goes after --reference)" : "");
    }
    if (is_run_directory(path)) {
      found.push_back(path);
      continue;
    }
    std::size_t found_here = 0;
    fs::recursive_directory_iterator walk(path, fs::directory_options::skip_permission_denied, error);
    if (error) usage_error("cannot read {}: {}", path.string(), error.message());
    for (auto entry = fs::begin(walk); entry != fs::end(walk); entry.increment(error)) {
      if (error) usage_error("cannot read below {}: {}", path.string(), error.message());
      if (!entry->is_directory(error)) continue;
      if (is_run_directory(entry->path())) {
        found.push_back(entry->path());
        ++found_here;
        entry.disable_recursion_pending();  // a run's own folders (checkpoints, videos) hold no runs
      } else if (fs::is_regular_file(entry->path() / "config.toml", error)) {
        spdlog::warn("skipping {}: it has config.toml but no eval.csv yet", entry->path().string());
      }
    }
    if (found_here == 0) {
      usage_error("{} holds no run directory (a directory with eval.csv and config.toml)", path.string());
    }
  }
  // The same run named twice (a sweep folder and one of its runs) is counted once.
  std::map<fs::path, fs::path> by_identity;
  for (const fs::path& directory : found) {
    std::error_code error;
    fs::path identity = fs::weakly_canonical(directory, error);
    if (error) identity = directory;
    by_identity.emplace(identity, directory.lexically_normal());
  }
  std::vector<fs::path> unique;
  for (const auto& entry : by_identity) unique.push_back(entry.second);
  std::sort(unique.begin(), unique.end());
  return unique;
}

nlohmann::json read_json_object_file(const fs::path& file) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(read_text(file));
  } catch (const nlohmann::json::exception& e) {
    usage_error("{} is not valid JSON: {}", file.string(), e.what());
  }
  if (!json.is_object()) usage_error("{}: expected a JSON object, found {}", file.string(), json.type_name());
  return json;
}

std::optional<RunSummary> read_run_summary(const fs::path& file) {
  if (!fs::exists(file)) return std::nullopt;
  nlohmann::json json = read_json_object_file(file);
  auto field = [&](const char* key, bool (nlohmann::json::*is_type)() const noexcept, const char* type) {
    const nlohmann::json* value = json.contains(key) ? &json[key] : nullptr;
    if (value != nullptr && !((*value).*is_type)()) usage_error("{}: {} = {} is not {}", file.string(), key, value->dump(), type);
    return value;
  };
  RunSummary summary;
  if (const auto* steps = field("env_steps", &nlohmann::json::is_number, "a number")) summary.env_steps = steps->get<std::int64_t>();
  // null: a run that evaluated no episode (run.eval_episodes = 0) has no return.
  if (json.contains("final_eval_return") && json["final_eval_return"].is_null()) {
    summary.final_eval_return = std::nan("");
  } else if (const auto* last = field("final_eval_return", &nlohmann::json::is_number, "a number")) {
    summary.final_eval_return = last->get<double>();
  }
  if (const auto* wall = field("wall_s", &nlohmann::json::is_number, "a number")) summary.wall_s = wall->get<double>();
  if (const auto* threads = field("threads", &nlohmann::json::is_number_integer, "an integer")) summary.threads = threads->get<int>();
  if (const auto* machine = field("machine", &nlohmann::json::is_string, "a string")) summary.machine = machine->get<std::string>();
  return summary;
}

// A run whose [method] swapped a part of its named method (method.relabeler = X, ...) is not that
// method: it is labelled "name[part=X,...]", so report and plot keep it apart.
static std::string method_label(const std::string& method, const Config& config) {
  const std::vector<std::string> known = method_names();
  if (std::find(known.begin(), known.end(), method) == known.end()) return method;
  const MethodSpec& spec = find_method(method);
  std::vector<std::string> swapped;
  const std::pair<const char*, const std::string*> parts[] = {
      {"agent", &spec.agent}, {"augmentation", &spec.augmentation}, {"relabeler", &spec.relabeler}};
  for (const auto& [part, named] : parts) {
    const std::string value = config.get_string(std::string("method.") + part, std::string());
    if (!value.empty() && value != *named) swapped.push_back(fmt::format("{}={}", part, value));
  }
  return swapped.empty() ? method : fmt::format("{}[{}]", method, fmt::join(swapped, ","));
}

RunResult load_run(const fs::path& directory) {
  RunResult run;
  run.directory = directory;
  const fs::path config_file = directory / "config.toml";
  try {
    // The trainer writes the fully resolved settings, so the file is parsed as it stands: an
    // `extends` it records for provenance must not be followed again.
    const Config config = Config::parse(read_text(config_file), config_file.string());
    run.task = config.get_string("run.task");
    run.method = config.get_string("run.method");
    run.obs = config.get_string("run.obs");
    run.seed = config.get_int("run.seed");
    run.action_repeat = static_cast<int>(config.get_int("env.action_repeat"));
    run.variant = config.get_string("run.variant", std::string());
    run.method = method_label(run.method, config);
    for (const std::string& key : config.keys()) run.settings[key] = config.value_argument(key);
  } catch (const UsageError& e) {
    const std::string message = e.what();
    // Parse errors already start with the file name; getter errors do not.
    if (message.rfind(config_file.string(), 0) == 0) throw;
    usage_error("{}: {}", config_file.string(), message);
  }
  if (run.task.empty() || run.method.empty() || run.obs.empty()) {
    usage_error("{}: run.task, run.method and run.obs must not be empty", config_file.string());
  }
  run.evaluations = read_evaluations(directory / "eval.csv");
  if (const auto summary = read_run_summary(directory / "summary.json")) run.finished_env_steps = summary->env_steps;
  return run;
}

std::vector<RunResult> load_runs(const std::vector<fs::path>& paths) {
  std::vector<RunResult> runs;
  for (const fs::path& directory : find_run_directories(paths)) {
    RunResult run = load_run(directory);
    // A run that has not evaluated yet (its eval.csv has the header only) has nothing to show.
    if (run.evaluations.empty()) {
      spdlog::warn("skipping {}: its eval.csv has no evaluation yet", directory.string());
      continue;
    }
    runs.push_back(std::move(run));
  }
  if (runs.empty()) usage_error("none of the runs found has an evaluation yet (every eval.csv holds its header only)");
  return runs;
}


namespace {

// report --by's keys must name a setting some run recorded: a typo would otherwise split nothing.
void check_by_keys(const std::vector<RunResult>& runs, const std::vector<std::string>& by_keys) {
  for (const std::string& key : by_keys) {
    const bool recorded = std::any_of(runs.begin(), runs.end(), [&key](const RunResult& run) { return run.settings.count(key) != 0; });
    if (recorded) continue;
    std::set<std::string> known;
    for (const RunResult& run : runs) {
      for (const auto& entry : run.settings) known.insert(entry.first);
    }
    usage_error("--by {}: no run's config.toml has this key{}", key, did_you_mean(key, {known.begin(), known.end()}));
  }
}

// The --by keys' values of a run, "unset" where its config.toml lacks the key.
std::vector<std::string> setting_values(const RunResult& run, const std::vector<std::string>& by_keys) {
  std::vector<std::string> values;
  for (const std::string& key : by_keys) {
    const auto value = run.settings.find(key);
    values.push_back(value == run.settings.end() ? "unset" : value->second);
  }
  return values;
}

// The label part of the --by keys: each key's last part ("critic_lr=0.0001"), or the whole key when
// two keys share their last part.
std::string setting_text(const std::vector<std::string>& values, const std::vector<std::string>& by_keys) {
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < by_keys.size(); ++i) {
    const std::string& key = by_keys[i];
    const std::string last = key.substr(key.rfind('.') + 1);
    const bool shared = std::count_if(by_keys.begin(), by_keys.end(), [&last](const std::string& other) {
                          return other.substr(other.rfind('.') + 1) == last;
                        }) > 1;
    parts.push_back(fmt::format("{}={}", shared ? key : last, values[i]));
  }
  return fmt::format("{}", fmt::join(parts, ", "));
}

std::optional<double> as_number(const std::string& text) {
  if (text.empty()) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

// Settings that change what a run learns. Storage choices (compression, keeping physics states,
// storing skipped frames for probes), speed and logging (channels_last, metrics_interval), the
// renderer for a states run, and bookkeeping (run.*: seed, threads, checkpoints, probes) do not;
// method.* names the method's parts, which the label already shows.
bool changes_learning(const std::string& key, const std::string& obs) {
  for (const char* ignored : {"buffer.compression", "buffer.physics", "buffer.skipped_frames", "agent.channels_last",
                              "agent.metrics_interval"}) {
    if (key == ignored) return false;
  }
  if (obs == "states" && key.rfind("env.render_", 0) == 0) return false;
  for (const char* section : {"agent.", "env.", "train.", "buffer."}) {
    if (key.rfind(section, 0) == 0) return true;
  }
  return false;
}

struct SettingValueLess {
  bool operator()(const std::string& a, const std::string& b) const { return setting_value_less(a, b); }
};

// How runs pooled as seeds of one group differ in settings that change what is learned: "" when they
// do not, else "agent.critic_lr (0.0001, 0.001); `--by agent.critic_lr` separates them". A key only
// some runs recorded comes from binaries older than the setting: only the values recorded count.
std::string pooled_differences(const std::vector<const RunResult*>& runs) {
  if (runs.size() < 2) return "";
  std::map<std::string, std::set<std::string, SettingValueLess>> values_of;  // in the order --by lists values
  for (const RunResult* run : runs) {
    for (const auto& [setting, value] : run->settings) {
      if (changes_learning(setting, run->obs)) values_of[setting].insert(value);
    }
  }
  std::vector<std::string> differing, keys;
  for (const auto& [setting, values] : values_of) {
    if (values.size() < 2) continue;
    differing.push_back(fmt::format("{} ({})", setting, fmt::join(values, ", ")));
    keys.push_back(setting);
  }
  if (differing.empty()) return "";
  // One --by is enough when the first key's values fix every other differing key's (the four
  // learning rates of a preset's override); otherwise each key is named.
  std::map<std::string, std::map<std::string, std::set<std::string>>> others_by_first;
  for (const RunResult* run : runs) {
    const std::vector<std::string> values = setting_values(*run, keys);
    for (std::size_t i = 0; i < keys.size(); ++i) others_by_first[values.front()][keys[i]].insert(values[i]);
  }
  bool first_decides = true;
  for (const auto& entry : others_by_first) {
    for (const auto& values : entry.second) first_decides = first_decides && values.second.size() == 1;
  }
  std::vector<std::string> options;
  for (const std::string& key : keys) {
    options.push_back("--by " + key);
    if (first_decides) break;
  }
  return fmt::format("{}; `{}` separates them", fmt::join(differing, "; "), fmt::join(options, " "));
}

}  // namespace

bool setting_value_less(const std::string& a, const std::string& b) {
  if (a == b) return false;
  if (a == "unset" || b == "unset") return a == "unset";
  const std::optional<double> x = as_number(a), y = as_number(b);
  if (x && y && *x != *y) return *x < *y;
  return natural_less(a, b) || (!natural_less(b, a) && a < b);
}

bool setting_less(const CurveGroup& a, const CurveGroup& b) {
  return std::lexicographical_compare(a.setting_values.begin(), a.setting_values.end(), b.setting_values.begin(),
                                      b.setting_values.end(), setting_value_less);
}

std::vector<CurveGroup> group_runs(const std::vector<RunResult>& runs, const std::vector<std::string>& by) {
  std::vector<std::string> by_keys;  // each key once
  for (const std::string& key : by) {
    if (std::find(by_keys.begin(), by_keys.end(), key) == by_keys.end()) by_keys.push_back(key);
  }
  check_by_keys(runs, by_keys);
  using Key = std::tuple<std::string, std::string, std::string, std::string, std::string, int>;
  std::map<Key, CurveGroup> groups;
  std::map<Key, std::vector<const RunResult*>> members;
  std::set<std::string> observation_kinds;
  for (const RunResult& run : runs) {
    observation_kinds.insert(run.obs);
    const std::vector<std::string> values = setting_values(run, by_keys);
    const std::string setting = setting_text(values, by_keys);
    const Key key{run.task, run.method, run.variant, setting, run.obs, run.action_repeat};
    members[key].push_back(&run);
    CurveGroup& group = groups[key];
    group.task = run.task;
    group.method = run.method;
    group.variant = run.variant;
    group.setting = setting;
    group.setting_values = values;
    group.obs = run.obs;
    group.action_repeat = run.action_repeat;
    SeedCurve seed;
    seed.seed = run.seed;
    seed.points = run.evaluations;
    seed.covered_env_steps = run.evaluations.empty() ? 0 : run.evaluations.back().env_step;
    if (run.finished_env_steps) seed.covered_env_steps = std::max(seed.covered_env_steps, *run.finished_env_steps);
    seed.source = run.directory.string();
    group.seeds.push_back(std::move(seed));
  }

  std::vector<CurveGroup> ordered;
  std::vector<std::string> differences;  // pooled_differences of each of `ordered`
  for (auto& entry : groups) {
    ordered.push_back(std::move(entry.second));
    differences.push_back(pooled_differences(members[entry.first]));
  }
  const bool mixed_obs = observation_kinds.size() > 1;
  for (CurveGroup& group : ordered) {
    group.label = group.method;
    std::vector<std::string> qualifiers;
    if (!group.variant.empty()) qualifiers.push_back(group.variant);
    if (!group.setting.empty()) qualifiers.push_back(group.setting);
    if (!qualifiers.empty()) group.label += fmt::format(" ({})", fmt::join(qualifiers, ", "));
    // A variant named after its observation kind (the demo's "states" and "pixels") already says it.
    if (mixed_obs && !variant_names_obs(group.variant, group.obs)) group.label += " [" + group.obs + "]";
  }
  // A label shared by groups of one task that differ only in action repeat gets "K=..." in every
  // task, so one label keeps one colour across a figure's panels.
  std::set<std::string> ambiguous_labels;
  std::map<std::pair<std::string, std::string>, std::set<int>> repeats_of;
  for (const CurveGroup& group : ordered) repeats_of[{group.task, group.label}].insert(group.action_repeat);
  for (const auto& entry : repeats_of) {
    if (entry.second.size() > 1) ambiguous_labels.insert(entry.first.second);
  }
  for (CurveGroup& group : ordered) {
    if (ambiguous_labels.count(group.label) != 0) group.label += fmt::format(" K={}", group.action_repeat);
  }

  // Runs pooled as seeds must differ in the seed only, or the mean over them mixes two experiments:
  // one warning per label and difference, naming its tasks.
  std::map<std::pair<std::string, std::string>, std::vector<std::string>> tasks_of;
  for (std::size_t g = 0; g < ordered.size(); ++g) {
    if (differences[g].empty()) continue;
    std::vector<std::string>& tasks = tasks_of[{ordered[g].label, differences[g]}];
    if (std::find(tasks.begin(), tasks.end(), ordered[g].task) == tasks.end()) tasks.push_back(ordered[g].task);
  }
  for (const auto& [what, tasks] : tasks_of) {
    spdlog::warn("{} on {} pools runs that differ in {}", what.first, fmt::join(tasks, ", "), what.second);
  }

  for (CurveGroup& group : ordered) {
    std::sort(group.seeds.begin(), group.seeds.end(), [](const SeedCurve& a, const SeedCurve& b) {
      return a.seed != b.seed ? a.seed < b.seed : a.source < b.source;
    });
    for (std::size_t i = 1; i < group.seeds.size(); ++i) {
      if (group.seeds[i].seed == group.seeds[i - 1].seed) {
        spdlog::warn("{} / {}: seed {} appears twice ({} and {}); both are counted", group.task, group.label,
                     group.seeds[i].seed, group.seeds[i - 1].source, group.seeds[i].source);
      }
    }
  }
  std::stable_sort(ordered.begin(), ordered.end(), [](const CurveGroup& a, const CurveGroup& b) {
    if (task_order(a.task) != task_order(b.task)) return task_order(a.task) < task_order(b.task);
    if (a.task != b.task) return a.task < b.task;
    if (method_order(a.method) != method_order(b.method)) return method_order(a.method) < method_order(b.method);
    if (a.method != b.method) return a.method < b.method;
    if (a.variant != b.variant) return natural_less(a.variant, b.variant);
    if (a.setting != b.setting) return setting_less(a, b);
    if (a.obs != b.obs) return a.obs < b.obs;
    return a.action_repeat < b.action_repeat;
  });
  return ordered;
}

std::vector<double> seed_values_at(const CurveGroup& group, std::int64_t env_step) {
  std::vector<double> values;
  for (const SeedCurve& seed : group.seeds) {
    if (seed.covered_env_steps < env_step) continue;  // still training: it has not got there yet
    const EvalPoint* point = last_point_at_or_before(seed, env_step);
    if (point != nullptr) values.push_back(point->episode_return);
  }
  return values;
}

SeedStatistic statistic_at(const CurveGroup& group, std::int64_t env_step) {
  return statistic_of(seed_values_at(group, env_step), static_cast<int>(group.seeds.size()));
}

SeedStatistic final_statistic(const CurveGroup& group) {
  std::vector<double> values;
  for (const SeedCurve& seed : group.seeds) {
    if (!seed.points.empty()) values.push_back(seed.points.back().episode_return);
  }
  return statistic_of(values, static_cast<int>(group.seeds.size()));
}

std::set<std::int64_t> evaluation_steps(const CurveGroup& group, std::int64_t max_env_step) {
  std::set<std::int64_t> steps;
  for (const SeedCurve& seed : group.seeds) {
    for (const EvalPoint& point : seed.points) {
      if (point.env_step <= max_env_step) steps.insert(point.env_step);
    }
  }
  return steps;
}

std::vector<CurveStatistic> mean_curve(const CurveGroup& group, std::int64_t max_env_step) {
  std::vector<CurveStatistic> curve;
  for (std::int64_t step : evaluation_steps(group, max_env_step)) {
    const SeedStatistic statistic = statistic_at(group, step);
    if (statistic.count > 0) curve.push_back(CurveStatistic{step, statistic});
  }
  return curve;
}

std::int64_t last_env_step(const CurveGroup& group) {
  std::int64_t last = 0;
  for (const SeedCurve& seed : group.seeds) {
    if (!seed.points.empty()) last = std::max(last, seed.points.back().env_step);
  }
  return last;
}

}  // namespace skipframe
