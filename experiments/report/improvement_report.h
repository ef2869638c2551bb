#pragma once
// `skipframe report DIR --improvement`: for every pair of methods, how often a run of one beats a
// run of the other at given env steps (experiments/report/score_comparison.h: the probability of improvement),
// task by task and over the tasks both have run, with a 95% stratified bootstrap interval.
//
// One table per env step. A row is a pair "X > Y" with X after Y in the paper's order (sac,
// sac_avg, sac_idm, sac_idm_aux, ...), so the paper's claims read as values above 0.5; the pairs
// are formed within the same observation kind and variant (and, within a task, action repeat), also
// between one method's groups of different report --by settings ("sac (critic_lr=0.001) > sac
// (critic_lr=0.0001)"). A task's cell is P(X > Y) over its seed pairs ("0.75 (n=2x2)": 2 seeds of X, 2 of Y), from each
// seed's last evaluation at or before the step (experiments/report/run_results.h); a task where either side has
// no seed there is "-" and left out of the row's mean. The over-tasks cell has no interval when a
// task counted has one seed of either method ("0.67 (1 task; no CI: 1 seed on cartpole-swingup)").
#include <cstdint>
#include <string>
#include <vector>

#include "experiments/report/run_results.h"

namespace skipframe {

std::string improvement_table(const std::vector<CurveGroup>& runs, const std::vector<std::int64_t>& steps, bool markdown);

}  // namespace skipframe
