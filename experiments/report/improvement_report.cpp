#include "experiments/report/improvement_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "core/util/env_step_text.h"
#include "experiments/report/score_comparison.h"
#include "core/util/text_table.h"

namespace skipframe {
namespace {

// Orders two groups' --by values as every other table does: by value, key by key.
bool values_less(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  return std::lexicographical_compare(a.begin(), a.end(), b.begin(), b.end(), setting_value_less);
}

// A row: methods X and Y (each with its report --by setting) under the same observation kind and variant.
struct PairKey {
  std::string x, x_setting, y, y_setting, obs, variant;
  std::vector<std::string> x_values, y_values;  // the settings' values, which order the rows
  bool operator<(const PairKey& other) const {
    const auto methods = [](const PairKey& key) { return std::make_tuple(method_order(key.x), key.x); };
    if (methods(*this) != methods(other)) return methods(*this) < methods(other);
    if (x_values != other.x_values) return values_less(x_values, other.x_values);
    const auto rest = [](const PairKey& key) { return std::make_tuple(method_order(key.y), key.y); };
    if (rest(*this) != rest(other)) return rest(*this) < rest(other);
    if (y_values != other.y_values) return values_less(y_values, other.y_values);
    return std::tie(x_setting, y_setting, obs, variant) <
           std::tie(other.x_setting, other.y_setting, other.obs, other.variant);
  }
};

std::string with_setting(const std::string& method, const std::string& setting) {
  return setting.empty() ? method : method + " (" + setting + ")";
}

std::string pair_label(const PairKey& pair, bool several_obs) {
  std::string label = with_setting(pair.x, pair.x_setting) + " > " + with_setting(pair.y, pair.y_setting);
  if (!pair.variant.empty()) label += " (" + pair.variant + ")";
  if (several_obs && !variant_names_obs(pair.variant, pair.obs)) label += " [" + pair.obs + "]";
  return label;
}

// "1 seed on cartpole-swingup", "1 seed on 3 tasks": why a row has no interval.
std::string single_seed_text(const std::vector<std::string>& tasks) {
  return tasks.size() == 1 ? "1 seed on " + tasks.front() : fmt::format("1 seed on {} tasks", tasks.size());
}

bool same_setting(const CurveGroup& a, const CurveGroup& b) {
  return a.task == b.task && a.obs == b.obs && a.variant == b.variant && a.action_repeat == b.action_repeat &&
         (a.method != b.method || a.setting != b.setting);
}

}  // namespace

std::string improvement_table(const std::vector<CurveGroup>& runs, const std::vector<std::int64_t>& steps, bool markdown) {
  std::vector<std::string> tasks;
  bool several_obs = false;
  for (const CurveGroup& group : runs) {
    if (group.reference) continue;
    if (std::find(tasks.begin(), tasks.end(), group.task) == tasks.end()) tasks.push_back(group.task);
    several_obs = several_obs || group.obs != runs.front().obs;
  }
  std::stable_sort(tasks.begin(), tasks.end(),
                   [](const std::string& a, const std::string& b) { return task_order(a) < task_order(b); });
  // Every pair of groups of one task and setting, the later method first.
  std::map<PairKey, std::map<std::string, std::pair<const CurveGroup*, const CurveGroup*>>> pairs;
  for (const CurveGroup& x : runs) {
    for (const CurveGroup& y : runs) {
      // The later method in the listing order first; methods outside the registries (a swapped
      // part's "name[part=X]") follow, by name; one method's --by settings, the later one first.
      const auto later = [](const CurveGroup& a, const CurveGroup& b) {
        const auto method_a = std::make_pair(method_order(a.method), a.method);
        const auto method_b = std::make_pair(method_order(b.method), b.method);
        return method_a != method_b ? method_a > method_b : setting_less(b, a);
      };
      if (x.reference || y.reference || !same_setting(x, y) || !later(x, y)) continue;
      pairs[PairKey{x.method, x.setting, y.method, y.setting, x.obs, x.variant, x.setting_values, y.setting_values}]
           [x.task] = {&x, &y};
    }
  }

  std::vector<std::string> header = {"pair"};
  header.insert(header.end(), tasks.begin(), tasks.end());
  header.push_back("over tasks [95% CI]");
  std::vector<ColumnAlign> align(header.size(), ColumnAlign::Right);
  align[0] = ColumnAlign::Left;
  const TableStyle style = markdown ? TableStyle::Markdown : TableStyle::Plain;

  std::string text;
  for (const std::int64_t step : steps) {
    std::vector<std::vector<std::string>> rows;
    for (const auto& [pair, by_task] : pairs) {
      std::vector<std::string> row = {pair_label(pair, several_obs)};
      std::vector<PairedScores> scores;
      std::vector<std::string> single_seed_tasks;
      for (const std::string& task : tasks) {
        const auto found = by_task.find(task);
        PairedScores task_scores;
        if (found != by_task.end()) {
          task_scores.x = seed_values_at(*found->second.first, step);
          task_scores.y = seed_values_at(*found->second.second, step);
        }
        if (task_scores.x.empty() || task_scores.y.empty()) {
          row.push_back("-");
          continue;
        }
        row.push_back(fmt::format("{:.2f} (n={}x{})", probability_of_improvement(task_scores.x, task_scores.y),
                                  task_scores.x.size(), task_scores.y.size()));
        if (task_scores.x.size() < 2 || task_scores.y.size() < 2) single_seed_tasks.push_back(task);
        scores.push_back(std::move(task_scores));
      }
      if (scores.empty()) continue;
      const ImprovementEstimate estimate = average_probability_of_improvement(scores);
      const std::string tasks_counted = fmt::format("{} task{}", estimate.tasks, estimate.tasks == 1 ? "" : "s");
      row.push_back(estimate.has_interval
                        ? fmt::format("{:.2f} [{:.2f}, {:.2f}] ({})", estimate.probability, estimate.low,
                                      estimate.high, tasks_counted)
                        : fmt::format("{:.2f} ({}; no CI: {})", estimate.probability, tasks_counted,
                                      single_seed_text(single_seed_tasks)));
      rows.push_back(std::move(row));
    }
    text += fmt::format("{}P(X > Y) at env step {}: how often a run of X beats a run of Y (0.5: no difference)\n\n",
                        text.empty() ? "" : "\n", format_env_step(step));
    text += rows.empty() ? std::string("no pair of methods has seeds at this step\n") : format_table(header, rows, align, style);
  }
  return text + "\nn=AxB: A seeds of X and B of Y, each seed's last evaluation at or before the step. The 95% CI is a "
                "stratified bootstrap over seeds (2000 resamples); a row with a task where either method has a single "
                "seed has none: one seed drawn again is that seed, whatever other seeds would score.\n";
}

}  // namespace skipframe
