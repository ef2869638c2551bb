#include "experiments/report/reference_curves.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <set>
#include <sstream>

#include "core/util/csv_table.h"
#include "core/util/errors.h"

namespace skipframe {
namespace {

// Interval between a seed's evaluations: the median gap, so one late or repeated row does not skew it.
std::int64_t evaluation_interval(const std::vector<EvalPoint>& points) {
  std::vector<std::int64_t> gaps;
  for (std::size_t i = 1; i < points.size(); ++i) {
    if (points[i].env_step > points[i - 1].env_step) gaps.push_back(points[i].env_step - points[i - 1].env_step);
  }
  if (gaps.empty()) return 0;
  std::nth_element(gaps.begin(), gaps.begin() + gaps.size() / 2, gaps.end());
  return gaps[gaps.size() / 2];
}

}  // namespace

std::string normalize_task_name(const std::string& name) {
  if (name.find('-') != std::string::npos) return name;
  // DrQ-v2 names ball_in_cup's only task "cup_catch".
  if (name == "cup_catch") return "ball_in_cup-catch";
  for (const char* domain : {"ball_in_cup", "point_mass"}) {
    const std::string prefix = std::string(domain) + "_";
    if (name.size() > prefix.size() && name.compare(0, prefix.size(), prefix) == 0) {
      return std::string(domain) + "-" + name.substr(prefix.size());
    }
  }
  const std::size_t underscore = name.find('_');
  if (underscore == std::string::npos || underscore == 0 || underscore + 1 == name.size()) return name;
  return name.substr(0, underscore) + "-" + name.substr(underscore + 1);
}

std::vector<CurveGroup> load_reference_curves(const std::filesystem::path& csv) {
  const CsvTable table = CsvTable::read(csv);
  const auto step_column = table.find_column("env_step")  ? table.find_column("env_step")
                           : table.find_column("frame") ? table.find_column("frame")
                                                        : table.find_column("step");
  const auto task_column = table.find_column("task") ? table.find_column("task") : table.find_column("env");
  const auto return_column =
      table.find_column("episode_return") ? table.find_column("episode_return") : table.find_column("episode_reward");
  const auto seed_column = table.find_column("seed");
  const auto agent_column = table.find_column("agent");
  if (!step_column || !task_column || !return_column || !seed_column) {
    usage_error(
        "{} is not a peer score file: expected the columns agent,task,seed,env_step,episode_return (the shipped "
        "experiments/reference/*.csv), step,episode_reward,env,seed,agent (drq) or "
        "frame,episode_reward,task,seed,agent (DrQ-v2's curves), but its header is {}",
        csv.string(), fmt::join(table.header(), ","));
  }
  const std::string fallback_agent = csv.stem().string();

  // (agent, task) -> seed -> points, in file order.
  std::map<std::pair<std::string, std::string>, std::map<std::int64_t, std::vector<EvalPoint>>> curves;
  for (std::size_t row = 0; row < table.row_count(); ++row) {
    const std::string agent = agent_column ? table.text(row, *agent_column) : fallback_agent;
    const std::string task = normalize_task_name(table.text(row, *task_column));
    if (task.empty()) usage_error("{}:{}: the task is empty", csv.string(), table.line_of(row));
    const std::int64_t step = table.integer(row, *step_column);
    const double episode_return = table.number(row, *return_column);
    const std::int64_t seed = table.integer(row, *seed_column);
    curves[{agent.empty() ? fallback_agent : agent, task}][seed].push_back(EvalPoint{step, episode_return});
  }

  std::vector<CurveGroup> groups;
  for (auto& [key, seeds] : curves) {
    CurveGroup group;
    group.method = key.first;
    group.task = key.second;
    group.obs = "pixels";
    group.reference = true;
    group.label = key.first;
    for (auto& [seed_number, points] : seeds) {
      std::stable_sort(points.begin(), points.end(),
                       [](const EvalPoint& a, const EvalPoint& b) { return a.env_step < b.env_step; });
      SeedCurve seed;
      seed.seed = seed_number;
      seed.points = std::move(points);
      seed.covered_env_steps = seed.points.back().env_step + evaluation_interval(seed.points);
      seed.source = csv.string();
      group.seeds.push_back(std::move(seed));
    }
    groups.push_back(std::move(group));
  }
  std::stable_sort(groups.begin(), groups.end(), [](const CurveGroup& a, const CurveGroup& b) {
    if (task_order(a.task) != task_order(b.task)) return task_order(a.task) < task_order(b.task);
    return a.task != b.task ? a.task < b.task : a.method < b.method;
  });
  return groups;
}

std::vector<CurveGroup> load_reference_files(const std::vector<std::filesystem::path>& csvs) {
  std::vector<CurveGroup> all;
  std::vector<std::string> stems;
  std::set<std::filesystem::path> seen;
  for (const auto& csv : csvs) {
    std::error_code error;
    if (!seen.insert(std::filesystem::weakly_canonical(csv, error)).second) continue;  // named twice
    for (CurveGroup& group : load_reference_curves(csv)) {
      all.push_back(std::move(group));
      stems.push_back(csv.stem().string());
    }
  }
  std::map<std::pair<std::string, std::string>, int> files_per_curve;
  for (const CurveGroup& group : all) ++files_per_curve[{group.task, group.method}];
  for (std::size_t i = 0; i < all.size(); ++i) {
    if (files_per_curve[{all[i].task, all[i].method}] > 1) all[i].label = all[i].method + " (" + stems[i] + ")";
  }
  std::stable_sort(all.begin(), all.end(), [](const CurveGroup& a, const CurveGroup& b) {
    if (task_order(a.task) != task_order(b.task)) return task_order(a.task) < task_order(b.task);
    return a.task != b.task ? a.task < b.task : a.label < b.label;
  });
  return all;
}

std::vector<std::filesystem::path> default_reference_curves() {
  const char* override_dir = std::getenv("SKIPFRAME_REFERENCE_DIR");
  const std::filesystem::path dir = override_dir != nullptr ? std::filesystem::path(override_dir)
                                                            : std::filesystem::path(SKIPFRAME_SOURCE_DIR) / "experiments" / "reference";
  return {dir / "drqv2.csv"};
}

std::vector<std::filesystem::path> reference_paths(const std::vector<std::string>& arguments) {
  std::vector<std::filesystem::path> paths;
  for (const std::string& argument : arguments) {
    std::string item;
    std::istringstream in(argument);
    while (std::getline(in, item, ',')) {
      if (!item.empty()) paths.emplace_back(item);
    }
  }
  return paths;
}

}  // namespace skipframe
