// The CPU allocator LibTorch uses in every skipframe program (agents/nn/torch_allocator.h): aligned
// as LibTorch's own, and reusing a freed buffer for the next request of the same size, which
// glibc's posix_memalign does not do for large buffers.
#include <gtest/gtest.h>
#include <c10/core/CPUAllocator.h>
#include <torch/torch.h>

#include <cstdint>

#include "agents/nn/torch_allocator.h"

namespace skipframe {
namespace {

TEST(TorchAllocator, IsTheOneLibTorchUses) {
  // The test binary does not set SKIPFRAME_TORCH_ALLOCATOR, so the registrar installed it.
  ASSERT_STREQ(torch_cpu_allocator_name(), "malloc");
  const torch::Tensor t = torch::empty({1000}, torch::kFloat);
  EXPECT_EQ(t.storage().data_ptr().get_deleter(), c10::GetAllocator(c10::DeviceType::CPU)->raw_deleter());
  EXPECT_NE(c10::GetAllocator(c10::DeviceType::CPU), c10::GetDefaultCPUAllocator());
}

TEST(TorchAllocator, AlignsEveryBufferTo64Bytes) {
  for (std::int64_t n : {1, 3, 17, 1000, 4097, 1 << 20, 7 << 20}) {
    const torch::Tensor t = torch::empty({n}, torch::kUInt8);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(t.data_ptr()) % 64, 0u) << n << " bytes";
  }
  const torch::Tensor none = torch::empty({0}, torch::kFloat);
  EXPECT_EQ(none.numel(), 0);
}

TEST(TorchAllocator, ReusesAFreedLargeBufferForTheSameSize) {
#if defined(__SANITIZE_ADDRESS__)
  // AddressSanitizer's malloc holds freed blocks in quarantine so that a use after free is caught:
  // with it, no allocator reuses a block at once (docs/architecture.md, "Sanitizer builds").
  GTEST_SKIP() << "AddressSanitizer build: freed blocks are quarantined, not reused";
#endif
  // An augmented batch pair at batch 128: 2 x 128 x 9 x 84 x 84 floats, 65 MB.
  const std::vector<std::int64_t> shape = {256, 9, 84, 84};
  const void* first = nullptr;
  {
    torch::Tensor a = torch::ones(shape);
    first = a.data_ptr();
    EXPECT_EQ(a.sum().item<double>(), static_cast<double>(a.numel()));
  }
  torch::Tensor b = torch::zeros(shape);
  EXPECT_EQ(b.data_ptr(), first) << "the freed 65 MB block was not reused: its pages fault in afresh";
  EXPECT_EQ(b.sum().item<double>(), 0.0);
}

}  // namespace
}  // namespace skipframe
