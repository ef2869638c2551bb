#include "agents/nn/torch_allocator.h"

#include <c10/core/Allocator.h>
#include <c10/core/CPUAllocator.h>

#include <cstdint>
#include <cstdlib>
#include <new>

#include "core/util/environment_switch.h"

// Referenced by the linker (CMakeLists.txt: -u skipframe_torch_allocator_anchor) so that this
// object file, and with it the registrar below, is part of every program that links the torch
// layer, whether or not the program calls anything here.
extern "C" {
int skipframe_torch_allocator_anchor = 0;
}

namespace skipframe {

namespace {

constexpr std::size_t kAlignment = 64;  // LibTorch's own CPU alignment (AVX-512 loads)

// The block malloc returned is kept just below the aligned address the tensor sees.
void free_aligned(void* aligned) {
  if (aligned == nullptr) return;
  std::free(static_cast<void**>(aligned)[-1]);
}

class MallocCpuAllocator final : public c10::Allocator {
 public:
  c10::DataPtr allocate(std::size_t bytes) const override {
    const c10::Device cpu(c10::DeviceType::CPU);
    if (bytes == 0) return {nullptr, nullptr, &free_aligned, cpu};
    void* block = std::malloc(bytes + kAlignment + sizeof(void*));
    if (block == nullptr) throw std::bad_alloc();
    const auto first_free = reinterpret_cast<std::uintptr_t>(block) + sizeof(void*);
    void* aligned = reinterpret_cast<void*>((first_free + kAlignment - 1) & ~(kAlignment - 1));
    static_cast<void**>(aligned)[-1] = block;
    return {aligned, aligned, &free_aligned, cpu};
  }
  c10::DeleterFnPtr raw_deleter() const override { return &free_aligned; }
};

bool use_default_allocator() {
  return environment_variable_is("SKIPFRAME_TORCH_ALLOCATOR", "default");
}

MallocCpuAllocator malloc_cpu_allocator;

// LibTorch registers its default at priority 0; a higher priority wins whichever registers first.
const bool registered = [] {
  if (use_default_allocator()) return false;
  c10::SetCPUAllocator(&malloc_cpu_allocator, /*priority=*/1);
  return true;
}();

}  // namespace

const char* torch_cpu_allocator_name() { return registered ? "malloc" : "default"; }

}  // namespace skipframe
