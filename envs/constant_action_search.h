#pragma once
// The best constant action for a window: the action that, held for the window's K control steps
// from its stored start state, comes closest to its recorded end state, each qpos and qvel
// coordinate counted in units of its scale. The pseudo-action probe's `best` candidate and the
// oracle relabeler's labels are this search, with this objective.
//
// The search runs golden section within the action bounds, one coordinate at a time, two sweeps,
// starting from a given action: the bracket shrinks to 0.618^20 (1e-4) of the range per
// coordinate. A point replaces the best only when it is better, so the result is never worse than
// the start. A local search, not a proof of optimality. Cost: 44 x |A| + 2 window replays.
#include <cstdint>
#include <vector>

#include "envs/physics_replay.h"

namespace skipframe {

// Golden-section steps per coordinate and sweeps over the coordinates.
constexpr int kConstantActionSearchSteps = 20;
constexpr int kConstantActionSearchSweeps = 2;

// Replays a window: restores `start`, applies each action of `sequence` (one control step each),
// and leaves the reached simulator state in `reached` (PhysicsReplay::physics_state's layout).
// With `reward_sum`, also adds up the task's reward after each step.
void replay_window(PhysicsReplay& env, const std::vector<double>& start, const std::vector<std::vector<double>>& sequence,
                   std::vector<double>& reached, double* reward_sum = nullptr);

// Sum over the qpos and qvel coordinates of ((reached - target) / scale)^2, split into the qpos
// part and the qvel part; `target` and `scale` hold the nq + nv coordinates, `reached` a full
// physics state (time first).
struct SquaredWindowError {
  double position = 0.0;
  double velocity = 0.0;
  double total = 0.0;  // summed in coordinate order (qpos then qvel), not position + velocity
};
SquaredWindowError squared_window_error(const std::vector<double>& reached, const double* target, const double* scale,
                                        int qpos_dim, int qvel_dim);

// The search above for the window from `start` to `target` (nq + nv coordinates), K = `steps`.
std::vector<double> best_constant_action(PhysicsReplay& env, const std::vector<double>& start, const double* target,
                                         const double* scale, int steps, const std::vector<double>& initial);

}  // namespace skipframe
