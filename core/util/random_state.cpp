#include "core/util/random_state.h"

#include <cmath>
#include <sstream>

#include "core/util/errors.h"

namespace skipframe {

RandomState::RandomState(std::uint32_t seed) { this->seed(seed); }

void RandomState::seed(std::uint32_t seed) {
  engine_.seed(seed);
  has_cached_gauss_ = false;
  cached_gauss_ = 0.0;
}

double RandomState::random_sample() {
  const std::uint32_t a = engine_() >> 5;
  const std::uint32_t b = engine_() >> 6;
  return (a * 67108864.0 + b) / 9007199254740992.0;
}

double RandomState::uniform(double low, double high) { return low + (high - low) * random_sample(); }

double RandomState::randn() {
  if (has_cached_gauss_) {
    has_cached_gauss_ = false;
    return cached_gauss_;
  }
  double x1, x2, r2;
  do {
    x1 = 2.0 * random_sample() - 1.0;
    x2 = 2.0 * random_sample() - 1.0;
    r2 = x1 * x1 + x2 * x2;
  } while (r2 >= 1.0 || r2 == 0.0);
  const double f = std::sqrt(-2.0 * std::log(r2) / r2);
  cached_gauss_ = f * x1;
  has_cached_gauss_ = true;
  return f * x2;
}

std::vector<double> RandomState::randn(int count) {
  std::vector<double> values(count);
  for (double& value : values) value = randn();
  return values;
}

std::string RandomState::serialize() const {
  std::ostringstream out;
  out.precision(17);
  out << engine_ << ' ' << has_cached_gauss_ << ' ' << cached_gauss_;
  return out.str();
}

void RandomState::deserialize(const std::string& text) {
  std::istringstream in(text);
  in >> engine_ >> has_cached_gauss_ >> cached_gauss_;
  if (!in) throw UsageError("random state: the saved generator state is malformed");
}

}  // namespace skipframe
