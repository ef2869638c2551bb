#pragma once
// dm_control's rewards.tolerance with all eight sigmoids (dm_control/utils/rewards.py).
//
// 1 inside [lower, upper]; outside, a sigmoid of the distance to the nearest bound in units of
// margin that equals value_at_margin at distance 1. margin = 0 makes it an indicator.
#include <string>

namespace skipframe {

enum class Sigmoid { Gaussian, Hyperbolic, LongTail, Reciprocal, Cosine, Linear, Quadratic, TanhSquared };

Sigmoid parse_sigmoid(const std::string& name);

// The sigmoid at distance d (>= 0) scaled so that it gives value_at_1 at d = 1.
double sigmoid_value(double d, double value_at_1, Sigmoid sigmoid);

double tolerance(double x, double lower, double upper, double margin = 0.0,
                 Sigmoid sigmoid = Sigmoid::Gaussian, double value_at_margin = 0.1);

}  // namespace skipframe
