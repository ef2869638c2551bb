#include "experiments/report/score_comparison.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

namespace skipframe {
namespace {

std::vector<double> drawn_again(const std::vector<double>& values, std::mt19937_64& random) {
  std::uniform_int_distribution<std::size_t> pick(0, values.size() - 1);
  std::vector<double> drawn(values.size());
  for (double& value : drawn) value = values[pick(random)];
  return drawn;
}

double mean_over_tasks(const std::vector<PairedScores>& tasks) {
  double sum = 0.0;
  for (const PairedScores& task : tasks) sum += probability_of_improvement(task.x, task.y);
  return sum / static_cast<double>(tasks.size());
}

}  // namespace

double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty()) throw std::invalid_argument("probability_of_improvement needs scores on both sides");
  double wins = 0.0;
  for (const double a : x) {
    for (const double b : y) wins += a > b ? 1.0 : a == b ? 0.5 : 0.0;
  }
  return wins / static_cast<double>(x.size() * y.size());
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) throw std::invalid_argument("quantile of no values");
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const auto below = static_cast<std::size_t>(std::floor(position));
  const std::size_t above = std::min(below + 1, values.size() - 1);
  return values[below] + (position - static_cast<double>(below)) * (values[above] - values[below]);
}

ImprovementEstimate average_probability_of_improvement(const std::vector<PairedScores>& tasks, int resamples,
                                                       std::uint64_t seed) {
  if (tasks.empty()) throw std::invalid_argument("average_probability_of_improvement needs at least one task");
  ImprovementEstimate estimate;
  estimate.tasks = static_cast<int>(tasks.size());
  estimate.probability = mean_over_tasks(tasks);
  std::mt19937_64 random(seed);
  std::vector<double> draws;
  draws.reserve(static_cast<std::size_t>(std::max(resamples, 0)));
  std::vector<PairedScores> drawn(tasks.size());
  for (int r = 0; r < resamples; ++r) {
    for (std::size_t t = 0; t < tasks.size(); ++t) {
      drawn[t].x = drawn_again(tasks[t].x, random);
      drawn[t].y = drawn_again(tasks[t].y, random);
    }
    draws.push_back(mean_over_tasks(drawn));
  }
  if (draws.empty()) draws.push_back(estimate.probability);
  estimate.low = quantile(draws, 0.025);
  estimate.high = quantile(draws, 0.975);
  return estimate;
}

}  // namespace skipframe
