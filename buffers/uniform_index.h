#pragma once
// An unbiased uniform integer in [0, count), defined here rather than by
// std::uniform_int_distribution, whose algorithm is left to each standard library: a seed must
// give the same batches with any compiler, and in a test written against known indices.
//
// Lemire's multiply-and-reject ("Fast random integer generation in an interval", 2019): one
// 64-bit draw in all but a count/2^64 fraction of cases, no division on the common path.
#include <cstdint>
#include <random>

namespace skipframe {

inline std::uint64_t uniform_index(std::mt19937_64& generator, std::uint64_t count) {
  __extension__ using u128 = unsigned __int128;
  u128 product = static_cast<u128>(generator()) * count;
  auto low = static_cast<std::uint64_t>(product);
  if (low < count) {
    const std::uint64_t threshold = (0 - count) % count;  // 2^64 mod count
    while (low < threshold) {
      product = static_cast<u128>(generator()) * count;
      low = static_cast<std::uint64_t>(product);
    }
  }
  return static_cast<std::uint64_t>(product >> 64);
}

}  // namespace skipframe
