#include "buffers/fifo_ring.h"

#include <gtest/gtest.h>

#include <memory>

namespace skipframe {
namespace {

TEST(FifoRing, KeepsOrderAndIdsThroughWrapAroundAndGrowth) {
  FifoRing<int> ring;
  ring.reserve(4);
  for (int i = 0; i < 3; ++i) ring.push_back(i);
  ring.pop_front(2);
  for (int i = 3; i < 6; ++i) ring.push_back(i);  // wraps within the 4 slots
  EXPECT_EQ(ring.size(), 4u);
  EXPECT_EQ(ring.capacity(), 4u);
  EXPECT_EQ(ring.begin_id(), 2);
  EXPECT_EQ(ring.end_id(), 6);
  for (int id = 2; id < 6; ++id) EXPECT_EQ(ring.at_id(id), id);
  ring.push_back(6);  // grows, keeping the order
  EXPECT_GE(ring.capacity(), 5u);
  for (std::size_t i = 0; i < ring.size(); ++i) EXPECT_EQ(ring[i], static_cast<int>(i) + 2);
  EXPECT_EQ(ring.front(), 2);
  EXPECT_EQ(ring.back(), 6);
  EXPECT_THROW(ring.pop_front(6), std::logic_error);
  ring.reset(100);
  EXPECT_TRUE(ring.empty());
  ring.push_back(7);
  EXPECT_EQ(ring.begin_id(), 100);
  EXPECT_EQ(ring.at_id(100), 7);
}

TEST(FifoRing, PoppedElementsReleaseWhatTheyOwn) {
  auto shared = std::make_shared<int>(1);
  FifoRing<std::shared_ptr<int>> ring;
  ring.push_back(shared);
  EXPECT_EQ(shared.use_count(), 2);
  ring.pop_front();
  EXPECT_EQ(shared.use_count(), 1);
}

}  // namespace
}  // namespace skipframe
