#include "experiments/report/iqm_report.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <tuple>

#include "core/util/env_step_text.h"
#include "core/util/text_table.h"
#include "envs/task_registry.h"
#include "experiments/report/score_comparison.h"

namespace skipframe {


double maximum_return(const std::string& task) {
  const std::vector<std::string> known = task_names();
  if (std::find(known.begin(), known.end(), task) == known.end()) return 1000.0;
  return static_cast<double>(make_task(task)->info().episode_steps);
}

std::vector<LabelGroups> groups_by_label(const std::vector<CurveGroup>& runs) {
  std::vector<LabelGroups> labels;
  for (const CurveGroup& group : runs) {
    if (group.reference) continue;
    auto found = std::find_if(labels.begin(), labels.end(), [&](const LabelGroups& l) { return l.label == group.label; });
    if (found == labels.end()) {
      labels.push_back(LabelGroups{group.label, group.method, {}});
      found = labels.end() - 1;
    }
    found->groups.push_back(&group);
  }
  std::stable_sort(labels.begin(), labels.end(), [](const LabelGroups& a, const LabelGroups& b) {
    return std::make_pair(method_order(a.method), a.method) < std::make_pair(method_order(b.method), b.method);
  });
  return labels;
}

std::vector<std::vector<double>> normalised_scores_at(const std::vector<const CurveGroup*>& groups,
                                                      std::int64_t env_step, std::map<std::string, double>& maxima) {
  std::vector<std::vector<double>> tasks;
  for (const CurveGroup* group : groups) {
    std::vector<double> scores = seed_values_at(*group, env_step);
    if (scores.empty()) continue;
    auto maximum = maxima.find(group->task);
    if (maximum == maxima.end()) maximum = maxima.emplace(group->task, maximum_return(group->task)).first;
    for (double& score : scores) score /= maximum->second;
    tasks.push_back(std::move(scores));
  }
  return tasks;
}

std::string iqm_table(const std::vector<CurveGroup>& runs, const std::vector<std::int64_t>& steps, bool markdown) {
  const std::vector<LabelGroups> labels = groups_by_label(runs);
  std::map<std::string, double> maxima;
  const std::vector<std::string> header = {"method", "tasks", "seeds", "IQM [95% CI]"};
  std::vector<ColumnAlign> align(header.size(), ColumnAlign::Right);
  align[0] = ColumnAlign::Left;
  std::string text;
  for (const std::int64_t step : steps) {
    std::vector<std::vector<std::string>> rows;
    for (const LabelGroups& label : labels) {
      const std::vector<std::vector<double>> tasks = normalised_scores_at(label.groups, step, maxima);
      std::vector<std::string> single_seed_tasks;
      for (const CurveGroup* group : label.groups) {
        if (seed_values_at(*group, step).size() == 1) single_seed_tasks.push_back(group->task);
      }
      if (tasks.empty()) continue;
      const AggregateEstimate estimate = interquartile_mean_over_tasks(tasks);
      const std::string value =
          estimate.has_interval
              ? fmt::format("{:.3f} [{:.3f}, {:.3f}]", estimate.value, estimate.low, estimate.high)
              : fmt::format("{:.3f} (no CI: 1 seed on {})", estimate.value,
                            single_seed_tasks.size() == 1 ? single_seed_tasks.front()
                                                          : fmt::format("{} tasks", single_seed_tasks.size()));
      rows.push_back({label.label, std::to_string(estimate.tasks), std::to_string(estimate.scores), value});
    }
    text += fmt::format("{}IQM of normalised return across tasks at env step {}\n\n", text.empty() ? "" : "\n",
                        format_env_step(step));
    text += rows.empty() ? std::string("no run has an evaluation at this step\n")
                         : format_table(header, rows, align, markdown ? TableStyle::Markdown : TableStyle::Plain);
  }
  return text +
         "\nInterquartile mean (Agarwal et al. 2021, rliable: the scores of every task's seeds pooled, the lowest and "
         "highest quarter dropped, the rest averaged) of each seed's last evaluation at or before the step divided by "
         "the task's maximum return (1000 on the DeepMind Control tasks, 250 on reach-duplo). 95% CI: stratified "
         "bootstrap, every task's seeds drawn again with replacement, 2000 resamples; none where a task has a single "
         "seed, as one seed drawn again is that seed. Rows over different tasks are not comparable.\n";
}

}  // namespace skipframe
