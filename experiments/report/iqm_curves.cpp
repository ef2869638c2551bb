#include "experiments/report/iqm_curves.h"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <map>

#include "core/util/env_step_text.h"
#include "core/util/errors.h"
#include "experiments/report/iqm_report.h"
#include "experiments/report/score_comparison.h"

namespace skipframe {

IqmCurves iqm_curves(const std::vector<CurveGroup>& runs) {
  // The groups are copied: the summary reads them after the caller's vector is gone.
  auto groups = std::make_shared<std::vector<CurveGroup>>();
  for (const CurveGroup& group : runs) {
    if (!group.reference) groups->push_back(group);
  }
  if (groups->empty()) usage_error("--iqm: no run to aggregate");
  std::vector<std::string> tasks;
  for (const CurveGroup& group : *groups) {
    if (std::find(tasks.begin(), tasks.end(), group.task) == tasks.end()) tasks.push_back(group.task);
  }
  std::stable_sort(tasks.begin(), tasks.end(),
                   [](const std::string& a, const std::string& b) { return task_order(a) < task_order(b); });
  const std::string panel = fmt::format("IQM across {} task{}: {}", tasks.size(), tasks.size() == 1 ? "" : "s",
                                        fmt::join(tasks, ", "));

  auto lines = std::make_shared<std::map<std::string, LabelGroups>>();  // by label
  IqmCurves curves;
  curves.tasks = static_cast<int>(tasks.size());
  for (const LabelGroups& label : groups_by_label(*groups)) {
    if (label.groups.size() != tasks.size()) {
      std::vector<std::string> lacking;
      for (const std::string& task : tasks) {
        const bool ran = std::any_of(label.groups.begin(), label.groups.end(),
                                     [&](const CurveGroup* group) { return group->task == task; });
        if (!ran) lacking.push_back(task);
      }
      spdlog::warn("--iqm: {} has no run of {}, so it is left out: every line is the IQM over the same {} tasks "
                   "(give only the runs of the tasks it ran to draw it)",
                   label.label, fmt::join(lacking, ", "), tasks.size());
      continue;
    }
    CurveGroup line = *label.groups.front();
    line.task = panel;
    line.seeds.clear();
    for (const CurveGroup* group : label.groups) line.seeds.insert(line.seeds.end(), group->seeds.begin(), group->seeds.end());
    (*lines)[label.label] = label;
    curves.groups.push_back(std::move(line));
  }
  if (curves.groups.empty()) usage_error("--iqm: no method ran all of the {} tasks given ({})", tasks.size(), fmt::join(tasks, ", "));

  curves.summary = [groups, lines](const CurveGroup& line, std::int64_t x_max) {
    const LabelGroups& label = lines->at(line.label);
    std::map<std::string, double> maxima;
    std::vector<CurvePoint> points;
    std::int64_t first_left_out = -1;
    for (const std::int64_t step : evaluation_steps(line, x_max)) {  // the seeds of all its tasks
      const std::vector<std::vector<double>> scores = normalised_scores_at(label.groups, step, maxima);
      if (scores.size() != label.groups.size()) {  // a task with no seed here yet
        if (first_left_out < 0 && !scores.empty()) first_left_out = step;
        continue;
      }
      const AggregateEstimate estimate = interquartile_mean_over_tasks(scores);
      const double none = std::numeric_limits<double>::quiet_NaN();
      points.push_back(CurvePoint{step, estimate.value, estimate.has_interval ? estimate.low : none,
                                  estimate.has_interval ? estimate.high : none, estimate.scores});
    }
    if (first_left_out >= 0) {
      spdlog::warn("--iqm: {}'s line leaves out the env steps from {} on where some of its tasks have no seed yet",
                   line.label, format_env_step(first_left_out));
    }
    return points;
  };
  return curves;
}

}  // namespace skipframe
