#pragma once
// The window average of prior work (Hashimoto & Tsuruoka 2021), the one place it is computed: a
// skipped-frame transition u = t + l straddles a_t for K - l env steps and a_{t+K} for l, so its
// average action is ((K - l) a_t + l a_{t+K}) / K = w a_t + (1 - w) a_{t+K}, w = (K - l) / K being
// the batch's window_first_weights. The average relabeler, its distance metric and the
// pseudo-action probe all read it from here.
#include <vector>

#include "buffers/transition_batch.h"

namespace skipframe {

// Throws std::invalid_argument when the batch has no (or mis-sized) window arrays: a D1 batch.
void check_window_arrays(const TransitionBatch& batch, const char* who);

// Coordinate `dim` of row `row`'s window average, in double: for K a power of two both products
// are exact, so a float result is the window formula rounded once.
inline double window_average(double first_weight, double first, double second) {
  return first_weight * first + (1.0 - first_weight) * second;
}
inline double window_average(const TransitionBatch& batch, int row, int dim) {
  const int k = row * batch.action_dim + dim;
  return window_average(batch.window_first_weights[row], batch.window_first_actions[k], batch.window_second_actions[k]);
}

// Every row's window average, [B, action_dim] as float.
void window_average_actions(const TransitionBatch& batch, std::vector<float>& out);

// Mean over rows of the L2 distance between batch.actions and the rows' window averages: how far
// a relabeler's labels are from prior work's.
double mean_distance_to_window_average(const TransitionBatch& batch);

}  // namespace skipframe
