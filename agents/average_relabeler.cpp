#include "agents/average_relabeler.h"

#include <fmt/format.h>

#include <stdexcept>

#include "core/phase_profile.h"

namespace skipframe {

void fill_window_average_actions(TransitionBatch& batch) {
  const std::size_t rows = static_cast<std::size_t>(batch.batch_size);
  const std::size_t size = rows * static_cast<std::size_t>(batch.action_dim);
  if (batch.window_first_actions.size() != size || batch.window_second_actions.size() != size ||
      batch.window_first_weights.size() != rows) {
    throw std::invalid_argument(fmt::format(
        "average relabeler: the batch has no window actions (first {}, second {}, weights {}; expected {}, {}, {}); "
        "is it a D2 batch?",
        batch.window_first_actions.size(), batch.window_second_actions.size(), batch.window_first_weights.size(), size,
        size, rows));
  }
  batch.actions.resize(size);
  const std::size_t dim = static_cast<std::size_t>(batch.action_dim);
  for (std::size_t i = 0; i < rows; ++i) {
    // In double: for K a power of two both products are exact, so the float result is the window
    // formula rounded once.
    const double w = batch.window_first_weights[i];
    for (std::size_t j = 0; j < dim; ++j) {
      const std::size_t k = i * dim + j;
      batch.actions[k] = static_cast<float>(w * batch.window_first_actions[k] + (1.0 - w) * batch.window_second_actions[k]);
    }
  }
}

void AverageRelabeler::relabel(TransitionBatch& skipped, Agent&) {
  const ScopedPhase phase("relabel");
  fill_window_average_actions(skipped);
}

}  // namespace skipframe
