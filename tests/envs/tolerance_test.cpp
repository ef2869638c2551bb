// rewards.tolerance against its closed forms, for every sigmoid.
#include "envs/tolerance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace skipframe {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Sigmoid kAllSigmoids[] = {Sigmoid::Gaussian, Sigmoid::Hyperbolic, Sigmoid::LongTail,
                                    Sigmoid::Reciprocal, Sigmoid::Cosine, Sigmoid::Linear,
                                    Sigmoid::Quadratic, Sigmoid::TanhSquared};

TEST(Tolerance, InsideBoundsIsOneForEverySigmoidIncludingTheEnds) {
  for (Sigmoid sigmoid : kAllSigmoids) {
    EXPECT_EQ(tolerance(0.5, 0.0, 1.0, 2.0, sigmoid), 1.0);
    EXPECT_EQ(tolerance(0.0, 0.0, 1.0, 2.0, sigmoid), 1.0);
    EXPECT_EQ(tolerance(1.0, 0.0, 1.0, 2.0, sigmoid), 1.0);
  }
}

TEST(Tolerance, EverySigmoidGivesValueAtMarginAtDistanceOne) {
  for (Sigmoid sigmoid : kAllSigmoids) {
    for (double v : {0.1, 0.25, 0.5, 0.9}) {
      // One margin (2.0) beyond either bound.
      EXPECT_NEAR(tolerance(3.0, 0.0, 1.0, 2.0, sigmoid, v), v, 1e-12);
      EXPECT_NEAR(tolerance(-2.0, 0.0, 1.0, 2.0, sigmoid, v), v, 1e-12);
    }
  }
}

TEST(Tolerance, SigmoidsMatchTheirClosedForms) {
  const double v = 0.1;
  for (double d : {0.0, 0.3, 0.7, 1.0, 1.5, 3.0}) {
    const double x = 1.0 + 2.0 * d;  // distance d margins above the upper bound 1
    EXPECT_NEAR(tolerance(x, 0.0, 1.0, 2.0, Sigmoid::Gaussian, v), std::pow(v, d * d), 1e-12);
    EXPECT_NEAR(tolerance(x, 0.0, 1.0, 2.0, Sigmoid::Hyperbolic, v), 1.0 / std::cosh(d * std::acosh(1.0 / v)), 1e-12);
    const double long_tail_scale = std::sqrt(1.0 / v - 1.0);
    EXPECT_NEAR(tolerance(x, 0.0, 1.0, 2.0, Sigmoid::LongTail, v),
                1.0 / ((d * long_tail_scale) * (d * long_tail_scale) + 1.0), 1e-12);
    EXPECT_NEAR(tolerance(x, 0.0, 1.0, 2.0, Sigmoid::Reciprocal, v), 1.0 / (d * (1.0 / v - 1.0) + 1.0), 1e-12);
    const double cosine_scaled = d * std::acos(2.0 * v - 1.0) / M_PI;
    EXPECT_NEAR(tolerance(x, 0.0, 1.0, 2.0, Sigmoid::Cosine, v),
                cosine_scaled < 1.0 ? (1.0 + std::cos(M_PI * cosine_scaled)) / 2.0 : 0.0, 1e-12);
    const double linear_scaled = d * (1.0 - v);
    EXPECT_NEAR(tolerance(x, 0.0, 1.0, 2.0, Sigmoid::Linear, v), linear_scaled < 1.0 ? 1.0 - linear_scaled : 0.0,
                1e-12);
    const double quadratic_scaled = d * std::sqrt(1.0 - v);
    EXPECT_NEAR(tolerance(x, 0.0, 1.0, 2.0, Sigmoid::Quadratic, v),
                quadratic_scaled < 1.0 ? 1.0 - quadratic_scaled * quadratic_scaled : 0.0, 1e-12);
    const double t = std::tanh(d * std::atanh(std::sqrt(1.0 - v)));
    EXPECT_NEAR(tolerance(x, 0.0, 1.0, 2.0, Sigmoid::TanhSquared, v), 1.0 - t * t, 1e-12);
  }
}

TEST(Tolerance, CompactSigmoidsCutOffBeyondTheirSupport) {
  // Linear with v = 0 reaches 0 exactly at one margin; cosine and quadratic likewise.
  EXPECT_EQ(tolerance(3.0, 0.0, 1.0, 2.0, Sigmoid::Linear, 0.0), 0.0);
  EXPECT_EQ(tolerance(10.0, 0.0, 1.0, 2.0, Sigmoid::Linear, 0.5), 0.0);
  EXPECT_EQ(tolerance(10.0, 0.0, 1.0, 2.0, Sigmoid::Cosine, 0.5), 0.0);
  EXPECT_EQ(tolerance(10.0, 0.0, 1.0, 2.0, Sigmoid::Quadratic, 0.5), 0.0);
  EXPECT_GT(tolerance(10.0, 0.0, 1.0, 2.0, Sigmoid::Gaussian, 0.5), 0.0);
}

TEST(Tolerance, ZeroMarginIsAnIndicator) {
  EXPECT_EQ(tolerance(0.06, 0.0, 0.06), 1.0);
  EXPECT_EQ(tolerance(0.0600001, 0.0, 0.06), 0.0);
  EXPECT_EQ(tolerance(-1e-9, 0.0, 0.06), 0.0);
}

TEST(Tolerance, InfiniteBoundsWork) {
  EXPECT_EQ(tolerance(1e9, 10.0, kInf, 10.0, Sigmoid::Linear, 0.0), 1.0);
  EXPECT_EQ(tolerance(-1e9, -kInf, 0.0), 1.0);
}

TEST(Tolerance, SuiteClosedForms) {
  for (double speed : {-3.0, 0.0, 2.5, 5.0, 9.99, 10.0, 12.0}) {
    // cheetah: clip(v/10, 0, 1)
    EXPECT_NEAR(tolerance(speed, 10.0, kInf, 10.0, Sigmoid::Linear, 0.0), std::clamp(speed / 10.0, 0.0, 1.0), 1e-12);
    // hopper hop: clip(v/2, 0, 1)
    EXPECT_NEAR(tolerance(speed, 2.0, kInf, 1.0, Sigmoid::Linear, 0.5), std::clamp(speed / 2.0, 0.0, 1.0), 1e-12);
    // walker move at 1 m/s: clip(v, 0, 1)
    EXPECT_NEAR(tolerance(speed, 1.0, kInf, 0.5, Sigmoid::Linear, 0.5), std::clamp(speed, 0.0, 1.0), 1e-12);
  }
  for (double u : {-2.0, -1.0, -0.5, 0.0, 0.3, 0.99, 1.0}) {
    // cartpole small_control: max(0, 1 - u^2) inside (-1, 1), 0 outside
    const double expected = std::abs(u) < 1.0 ? 1.0 - u * u : 0.0;
    EXPECT_NEAR(tolerance(u, 0.0, 0.0, 1.0, Sigmoid::Quadratic, 0.0), expected, 1e-12);
  }
  for (double x : {-3.0, -1.0, 0.0, 0.5, 2.0}) {
    // gaussian around 0: 0.1^((x/margin)^2)
    EXPECT_NEAR(tolerance(x, 0.0, 0.0, 2.0), std::pow(0.1, (x / 2.0) * (x / 2.0)), 1e-12);
  }
}

TEST(Tolerance, InvalidArgumentsAreRefused) {
  EXPECT_THROW(tolerance(0.0, 1.0, 0.0), std::invalid_argument);         // lower > upper
  EXPECT_THROW(tolerance(0.0, 0.0, 1.0, -1.0), std::invalid_argument);   // negative margin
  EXPECT_THROW(tolerance(5.0, 0.0, 1.0, 1.0, Sigmoid::Gaussian, 0.0), std::invalid_argument);
  EXPECT_THROW(tolerance(5.0, 0.0, 1.0, 1.0, Sigmoid::Gaussian, 1.0), std::invalid_argument);
  EXPECT_THROW(tolerance(5.0, 0.0, 1.0, 1.0, Sigmoid::Linear, 1.0), std::invalid_argument);
  EXPECT_NO_THROW(tolerance(5.0, 0.0, 1.0, 1.0, Sigmoid::Linear, 0.0));
  // Checked in bounds too, as dm_control does.
  EXPECT_THROW(tolerance(0.5, 0.0, 1.0, 1.0, Sigmoid::Hyperbolic, 0.0), std::invalid_argument);
}

TEST(Tolerance, SigmoidNamesParse) {
  EXPECT_EQ(parse_sigmoid("long_tail"), Sigmoid::LongTail);
  EXPECT_EQ(parse_sigmoid("tanh_squared"), Sigmoid::TanhSquared);
  EXPECT_ANY_THROW(parse_sigmoid("logistic"));
}

}  // namespace
}  // namespace skipframe
