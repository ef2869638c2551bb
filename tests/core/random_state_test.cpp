#include "core/util/random_state.h"

#include <gtest/gtest.h>

namespace skipframe {
namespace {

TEST(RandomState, RandomSampleMatchesNumpy) {
  RandomState random(42);
  EXPECT_DOUBLE_EQ(random.random_sample(), 0.3745401188473625);
  RandomState zero(0);
  EXPECT_DOUBLE_EQ(zero.random_sample(), 0.5488135039273248);
}

TEST(RandomState, RandnMatchesNumpyIncludingTheCachedPair) {
  RandomState random(42);
  const std::vector<double> values = random.randn(3);
  ASSERT_EQ(values.size(), 3u);
  EXPECT_DOUBLE_EQ(values[0], 0.4967141530112327);
  EXPECT_DOUBLE_EQ(values[1], -0.1382643011711847);
  EXPECT_DOUBLE_EQ(values[2], 0.6476885381006925);
}

TEST(RandomState, UniformScalesRandomSample) {
  RandomState a(7), b(7);
  const double u = a.random_sample();
  EXPECT_DOUBLE_EQ(b.uniform(-2.0, 3.0), -2.0 + 5.0 * u);
}

TEST(RandomState, ReseedingRestartsTheStreamAndDropsTheCache) {
  RandomState random(42);
  random.randn();  // leaves a cached value
  random.seed(42);
  EXPECT_DOUBLE_EQ(random.randn(), 0.4967141530112327);
}

TEST(RandomState, SerializeRoundTripsMidStream) {
  RandomState original(123);
  original.randn();  // cached Gaussian pending
  original.random_sample();
  RandomState restored(0);
  restored.deserialize(original.serialize());
  for (int i = 0; i < 10; ++i) EXPECT_EQ(original.randn(), restored.randn());
  EXPECT_EQ(original.random_sample(), restored.random_sample());
}

TEST(RandomState, MalformedStateIsRefused) {
  RandomState random(1);
  EXPECT_ANY_THROW(random.deserialize("not a generator state"));
}

}  // namespace
}  // namespace skipframe
