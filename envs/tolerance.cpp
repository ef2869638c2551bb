#include "envs/tolerance.h"

#include <cmath>
#include <stdexcept>

#include "core/util/errors.h"

namespace skipframe {

Sigmoid parse_sigmoid(const std::string& name) {
  if (name == "gaussian") return Sigmoid::Gaussian;
  if (name == "hyperbolic") return Sigmoid::Hyperbolic;
  if (name == "long_tail") return Sigmoid::LongTail;
  if (name == "reciprocal") return Sigmoid::Reciprocal;
  if (name == "cosine") return Sigmoid::Cosine;
  if (name == "linear") return Sigmoid::Linear;
  if (name == "quadratic") return Sigmoid::Quadratic;
  if (name == "tanh_squared") return Sigmoid::TanhSquared;
  usage_error("sigmoid '{}' is not one of: gaussian, hyperbolic, long_tail, reciprocal, cosine, "
              "linear, quadratic, tanh_squared", name);
}

double sigmoid_value(double d, double v, Sigmoid sigmoid) {
  const bool zero_allowed = sigmoid == Sigmoid::Cosine || sigmoid == Sigmoid::Linear ||
                            sigmoid == Sigmoid::Quadratic;
  if (zero_allowed ? !(v >= 0.0 && v < 1.0) : !(v > 0.0 && v < 1.0)) {
    throw std::invalid_argument(zero_allowed ? "tolerance: value_at_margin must be in [0, 1)"
                                             : "tolerance: value_at_margin must be in (0, 1)");
  }
  switch (sigmoid) {
    case Sigmoid::Gaussian: {
      const double scale = std::sqrt(-2.0 * std::log(v));
      return std::exp(-0.5 * (d * scale) * (d * scale));
    }
    case Sigmoid::Hyperbolic: {
      const double scale = std::acosh(1.0 / v);
      return 1.0 / std::cosh(d * scale);
    }
    case Sigmoid::LongTail: {
      const double scale = std::sqrt(1.0 / v - 1.0);
      return 1.0 / ((d * scale) * (d * scale) + 1.0);
    }
    case Sigmoid::Reciprocal: {
      const double scale = 1.0 / v - 1.0;
      return 1.0 / (std::abs(d) * scale + 1.0);
    }
    case Sigmoid::Cosine: {
      const double scale = std::acos(2.0 * v - 1.0) / M_PI;
      const double scaled = d * scale;
      return std::abs(scaled) < 1.0 ? (1.0 + std::cos(M_PI * scaled)) / 2.0 : 0.0;
    }
    case Sigmoid::Linear: {
      const double scaled = d * (1.0 - v);
      return std::abs(scaled) < 1.0 ? 1.0 - scaled : 0.0;
    }
    case Sigmoid::Quadratic: {
      const double scaled = d * std::sqrt(1.0 - v);
      return std::abs(scaled) < 1.0 ? 1.0 - scaled * scaled : 0.0;
    }
    case Sigmoid::TanhSquared: {
      const double scale = std::atanh(std::sqrt(1.0 - v));
      const double t = std::tanh(d * scale);
      return 1.0 - t * t;
    }
  }
  throw std::logic_error("unreachable sigmoid");
}

double tolerance(double x, double lower, double upper, double margin, Sigmoid sigmoid,
                 double value_at_margin) {
  if (lower > upper) throw std::invalid_argument("tolerance: lower bound must be <= upper bound");
  if (margin < 0.0) throw std::invalid_argument("tolerance: margin must be non-negative");
  const bool in_bounds = lower <= x && x <= upper;
  if (margin == 0.0) return in_bounds ? 1.0 : 0.0;
  // Evaluated in bounds too, as dm_control does, so a bad value_at_margin is refused everywhere.
  const double d = in_bounds ? 0.0 : (x < lower ? lower - x : x - upper) / margin;
  const double value = sigmoid_value(d, value_at_margin, sigmoid);
  return in_bounds ? 1.0 : value;
}

}  // namespace skipframe
