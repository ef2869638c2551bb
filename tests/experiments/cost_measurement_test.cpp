// The size exponents `bench costs` fits from two measurements (experiments/bench/cost_measurement.h):
// exact on a power law whatever the sizes' ratio, clamped, and the arithmetic's when noise makes
// the smaller measurement no faster.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "experiments/bench/cost_measurement.h"

namespace skipframe {
namespace {

TEST(CostMeasurement, FitsTheExponentOfAPowerLaw) {
  EXPECT_NEAR(fitted_size_exponent(160.0, 128, 40.0, 32, 1.0), 1.0, 1e-12);
  EXPECT_NEAR(fitted_size_exponent(100.0, 1024, 100.0 / std::pow(4.0, 1.5), 256, 2.0), 1.5, 1e-12);
  // A ratio other than 4 (batch 10 measured again at 2).
  EXPECT_NEAR(fitted_size_exponent(50.0, 10, 50.0 / std::pow(5.0, 0.8), 2, 1.0), 0.8, 1e-12);
}

TEST(CostMeasurement, ClampsAndFallsBackToTheArithmetic) {
  EXPECT_EQ(fitted_size_exponent(100.0, 128, 99.99, 32, 1.0), 0.3);   // barely faster: clamped
  EXPECT_EQ(fitted_size_exponent(1e6, 1024, 1.0, 256, 2.0), 2.5);     // far faster: clamped
  EXPECT_EQ(fitted_size_exponent(100.0, 128, 100.0, 32, 1.0), 1.0);   // not faster: no fit
  EXPECT_EQ(fitted_size_exponent(100.0, 128, 120.0, 32, 1.0), 1.0);
  EXPECT_EQ(fitted_size_exponent(100.0, 128, 0.0, 32, 2.0), 2.0);     // not finite
  EXPECT_EQ(fitted_size_exponent(std::numeric_limits<double>::quiet_NaN(), 128, 10.0, 32, 1.0), 1.0);
  EXPECT_EQ(fitted_size_exponent(100.0, 32, 10.0, 32, 2.0), 2.0);     // the same size twice
}

}  // namespace
}  // namespace skipframe
