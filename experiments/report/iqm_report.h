#pragma once
// `skipframe report DIR --iqm`: each method's interquartile mean (IQM) of normalised returns across
// tasks, with a 95% stratified bootstrap interval (experiments/report/score_comparison.h), as rliable
// reports an aggregate (Agarwal et al., "Deep RL at the Edge of the Statistical Precipice", NeurIPS
// 2021).
//
// One table per env step. A row is a label of group_runs (a method, variant and observation kind)
// over the tasks where it has seeds at the step; each seed contributes its last evaluation at or
// before the step (experiments/report/run_results.h), divided by the task's maximum return: its
// episode's control steps, since every reward is at most 1 (1000 on the DeepMind Control tasks,
// 250 on reach-duplo; 1000 for a task this build does not know). A row where a task has a single
// seed has no interval, and says which task.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "experiments/report/run_results.h"

namespace skipframe {

// The greatest return an episode of `task` can reach (see above).
double maximum_return(const std::string& task);

// A label's groups, one per task it ran: a row of report --iqm, a line of plot --iqm.
struct LabelGroups {
  std::string label;
  std::string method;
  std::vector<const CurveGroup*> groups;
};

// Our runs' labels (peers' curves left out) in the paper's method order, a method's labels in the
// order group_runs gave them; the groups point into `runs`.
std::vector<LabelGroups> groups_by_label(const std::vector<CurveGroup>& runs);

// Each task's seeds at `env_step` (seed_values_at) divided by the task's maximum return, for the
// groups that have seeds there, in the groups' order; `maxima` caches maximum_return by task.
std::vector<std::vector<double>> normalised_scores_at(const std::vector<const CurveGroup*>& groups,
                                                      std::int64_t env_step, std::map<std::string, double>& maxima);

std::string iqm_table(const std::vector<CurveGroup>& runs, const std::vector<std::int64_t>& steps, bool markdown);

}  // namespace skipframe
