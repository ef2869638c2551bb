#pragma once
// The torch::Device for a device setting, checked (agents/nn/torch_runtime.h, check_device).
#include <c10/core/Device.h>

#include <string>

namespace skipframe {

c10::Device resolve_device(const std::string& device);

}  // namespace skipframe
