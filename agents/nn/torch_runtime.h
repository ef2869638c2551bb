#pragma once
// Process-wide LibTorch settings: the device the networks run on and the intra-op thread count
// (LibTorch defaults to 1 thread here; docs/agents.md "Settings", docs/benchmarks.md "Two threads").
// Torch-free header.
#include <string>

#include "core/util/settings_table.h"

namespace skipframe {

struct TorchRuntimeSettings {
  std::string device = "cpu";  // cpu | cuda | cuda:N
  int threads = 1;             // torch::set_num_threads (OpenMP: oneDNN and OpenBLAS follow it)
};

// Keys "device" and "threads".
const SettingsTable<TorchRuntimeSettings>& torch_runtime_settings();

// Checks the device (UsageError when it is malformed, or cuda without a CUDA-enabled LibTorch and
// a visible GPU) and sets the thread count.
void apply_torch_runtime(const TorchRuntimeSettings& settings);

// UsageError unless `device` names a usable device.
void check_device(const std::string& device);

int torch_thread_count();

}  // namespace skipframe
