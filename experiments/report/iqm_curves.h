#pragma once
// `skipframe plot --iqm`: rliable's sample-efficiency curve (Agarwal et al. 2021). One line per label
// of group_runs (a method, with its variant and --by setting): at each env step where some seed
// evaluated, the IQM of its tasks' normalised returns and its 95% stratified bootstrap interval as
// the band, the numbers `report --iqm --at` that step prints (experiments/report/iqm_report.h).
//
// Every line covers the same tasks, as an IQM over other tasks is another quantity: a label that
// ran only some of the runs' tasks is left out, with a warning naming the tasks it lacks. A step
// where one of a line's tasks has no seed yet (runs still training) is left out of the line, with
// a warning saying where the line ends; a step where a task has a single seed has no band there
// (NaN edges, which gnuplot leaves unshaded).
#include <memory>
#include <string>
#include <vector>

#include "experiments/report/learning_curve_plot.h"
#include "experiments/report/run_results.h"

namespace skipframe {

struct IqmCurves {
  // One group per label, all in one panel named for the tasks; its seeds are the label's runs over
  // every task (the legend's n).
  std::vector<CurveGroup> groups;
  CurveSummary summary;  // each group's IQM and interval, for LearningCurvePlotOptions::summary
  int tasks = 0;
};

// Peers' curves in `runs` are skipped (the plot command refuses them). UsageError when `runs` has
// no run of ours, or no label ran every task.
IqmCurves iqm_curves(const std::vector<CurveGroup>& runs);

}  // namespace skipframe
