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

TEST(FifoRing, RecordsNeverWrapAroundTheEndOfTheArray) {
  // Records of 6 values (cheetah's actions): without record sizing, the default capacities (64,
  // 128, ...) are not multiples of 6, and once the ring pops, a record can straddle the end.
  FifoRing<double> ring;
  ring.set_record_size(6);
  std::int64_t next_record = 0, oldest_record = 0;
  for (int round = 0; round < 500; ++round) {
    for (int r = 0; r < 3; ++r, ++next_record) {
      for (int j = 0; j < 6; ++j) ring.push_back(static_cast<double>(next_record * 10 + j));
    }
    while (next_record - oldest_record > 17) {  // keep at most 17 records: the ring wraps
      ring.pop_front(6);
      ++oldest_record;
    }
    EXPECT_EQ(ring.capacity() % 6, 0u);
    if (round == 0) {
      EXPECT_THROW(ring.set_record_size(3), std::logic_error) << "only before the first push";
    }
    for (std::int64_t record = oldest_record; record < next_record; ++record) {
      const double* values = &ring.at_id(record * 6);
      for (int j = 0; j < 6; ++j) ASSERT_EQ(values[j], static_cast<double>(record * 10 + j)) << "record " << record;
    }
  }
}

}  // namespace
}  // namespace skipframe
