#include "experiments/report/iqm_curves.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <map>
#include <memory>
#include <set>

#include "core/util/errors.h"
#include "experiments/report/iqm_report.h"
#include "experiments/report/score_comparison.h"

namespace skipframe {

IqmCurves iqm_curves(const std::vector<CurveGroup>& runs) {
  std::vector<std::string> tasks;
  for (const CurveGroup& group : runs) {
    if (!group.reference && std::find(tasks.begin(), tasks.end(), group.task) == tasks.end()) {
      tasks.push_back(group.task);
    }
  }
  if (tasks.empty()) usage_error("--iqm: no run to aggregate");
  std::stable_sort(tasks.begin(), tasks.end(), [](const std::string& a, const std::string& b) {
    return task_order(a) != task_order(b) ? task_order(a) < task_order(b) : a < b;
  });
  const std::string panel = fmt::format("IQM across {} task{}: {}", tasks.size(), tasks.size() == 1 ? "" : "s",
                                        fmt::join(tasks, ", "));

  // Each drawn label's groups, one per task: what the summary aggregates.
  auto members = std::make_shared<std::map<std::string, std::vector<CurveGroup>>>();
  std::vector<std::string> labels;
  for (const CurveGroup& group : runs) {
    if (group.reference) continue;
    if (members->count(group.label) == 0) labels.push_back(group.label);
    (*members)[group.label].push_back(group);
  }
  IqmCurves curves;
  curves.tasks = static_cast<int>(tasks.size());
  std::map<std::string, std::string> drawn_label;  // group_runs' label -> the legend's
  for (const std::string& label : labels) {
    const std::vector<CurveGroup>& groups = members->at(label);
    CurveGroup line = groups.front();
    line.task = panel;
    line.label = groups.size() == tasks.size() ? label : fmt::format("{} ({} of {} tasks)", label, groups.size(), tasks.size());
    line.seeds.clear();
    for (const CurveGroup& group : groups) line.seeds.insert(line.seeds.end(), group.seeds.begin(), group.seeds.end());
    drawn_label[line.label] = label;
    curves.groups.push_back(std::move(line));
  }
  curves.summary = [members, drawn_label](const CurveGroup& line, std::int64_t x_max) {
    const std::vector<CurveGroup>& groups = members->at(drawn_label.at(line.label));
    std::set<std::int64_t> steps;
    for (const SeedCurve& seed : line.seeds) {
      for (const EvalPoint& point : seed.points) {
        if (point.env_step <= x_max) steps.insert(point.env_step);
      }
    }
    std::vector<CurvePoint> points;
    for (const std::int64_t step : steps) {
      std::vector<std::vector<double>> scores;
      for (const CurveGroup& group : groups) {
        std::vector<double> values = seed_values_at(group, step);
        if (values.empty()) break;  // this task has no seed here yet: no IQM over all of them
        const double maximum = maximum_return(group.task);
        for (double& value : values) value /= maximum;
        scores.push_back(std::move(values));
      }
      if (scores.size() != groups.size()) continue;
      const AggregateEstimate estimate = interquartile_mean_over_tasks(scores);
      const double low = estimate.has_interval ? estimate.low : estimate.value;
      const double high = estimate.has_interval ? estimate.high : estimate.value;
      points.push_back(CurvePoint{step, estimate.value, low, high, estimate.scores});
    }
    return points;
  };
  return curves;
}

}  // namespace skipframe
