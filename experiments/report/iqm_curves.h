#pragma once
// `skipframe plot --iqm`: rliable's sample-efficiency curve (Agarwal et al. 2021). One line per label
// of group_runs (a method, with its variant and --by setting) across every task it ran: at each env
// step where some seed evaluated, the IQM of the tasks' normalised returns and its 95% stratified
// bootstrap interval as the band, exactly as `report --iqm` computes them at that step
// (experiments/report/iqm_report.h). A step where one of a label's tasks has no seed yet (runs still
// training) is left out of its line, as an IQM over fewer tasks is another quantity; a step where a
// task has a single seed has no band there.
#include <string>
#include <vector>

#include "experiments/report/learning_curve_plot.h"
#include "experiments/report/run_results.h"

namespace skipframe {

struct IqmCurves {
  // One group per label, all in one panel named for the tasks; its seeds are the label's runs over
  // every task (the legend's n). A label with fewer tasks than the panel says how many it has:
  // "sac_idm_aux (3 of 4 tasks)".
  std::vector<CurveGroup> groups;
  CurveSummary summary;  // each group's IQM and interval, for LearningCurvePlotOptions::summary
  int tasks = 0;
};

// Peers' curves are not accepted: their scores are a different budget's. UsageError when `runs` has
// no run of ours.
IqmCurves iqm_curves(const std::vector<CurveGroup>& runs);

}  // namespace skipframe
