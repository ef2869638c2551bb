#include "buffers/window_average.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

namespace skipframe {

void check_window_arrays(const TransitionBatch& batch, const char* who) {
  const std::size_t rows = static_cast<std::size_t>(batch.batch_size);
  const std::size_t size = rows * static_cast<std::size_t>(batch.action_dim);
  if (batch.window_first_actions.size() != size || batch.window_second_actions.size() != size ||
      batch.window_first_weights.size() != rows) {
    throw std::invalid_argument(fmt::format(
        "{}: the batch has no window actions (first {}, second {}, weights {}; expected {}, {}, {}); is it a D2 "
        "batch?",
        who, batch.window_first_actions.size(), batch.window_second_actions.size(), batch.window_first_weights.size(),
        size, size, rows));
  }
}

void window_average_actions(const TransitionBatch& batch, std::vector<float>& out) {
  check_window_arrays(batch, "window average");
  out.resize(static_cast<std::size_t>(batch.batch_size) * batch.action_dim);
  for (int i = 0; i < batch.batch_size; ++i) {
    for (int j = 0; j < batch.action_dim; ++j) {
      out[static_cast<std::size_t>(i) * batch.action_dim + j] = static_cast<float>(window_average(batch, i, j));
    }
  }
}

double mean_distance_to_window_average(const TransitionBatch& batch) {
  check_window_arrays(batch, "distance to the window average");
  if (batch.batch_size < 1) return 0.0;
  double total = 0.0;
  for (int i = 0; i < batch.batch_size; ++i) {
    double squared = 0.0;
    for (int j = 0; j < batch.action_dim; ++j) {
      const double difference = batch.actions[static_cast<std::size_t>(i) * batch.action_dim + j] - window_average(batch, i, j);
      squared += difference * difference;
    }
    total += std::sqrt(squared);
  }
  return total / batch.batch_size;
}

}  // namespace skipframe
