#include "agents/nn/torch_runtime.h"

#include <torch/cuda.h>
#include <torch/utils.h>

#include "agents/nn/torch_device.h"
#include "core/util/errors.h"

namespace skipframe {

const SettingsTable<TorchRuntimeSettings>& torch_runtime_settings() {
  static const SettingsTable<TorchRuntimeSettings> table = [] {
    SettingsTable<TorchRuntimeSettings> t("runtime setting");
    t.add_custom(
         "device", "string", "cpu, cuda or cuda:N",
         [](TorchRuntimeSettings& s, const std::string& text) {
           const std::string value = settings_text::unquote(text);
           if (value != "cpu" && value != "cuda" && value.rfind("cuda:", 0) != 0) return false;
           s.device = value;
           return true;
         },
         [](const TorchRuntimeSettings& s) { return s.device; },
         "where the networks run; cuda needs a CUDA-enabled LibTorch and a visible GPU")
        .add("threads", &TorchRuntimeSettings::threads, 1, 1024, "LibTorch intra-op threads (torch::set_num_threads)");
    return t;
  }();
  return table;
}

c10::Device resolve_device(const std::string& device) {
  if (device == "cpu") return c10::Device(c10::kCPU);
  if (device == "cuda" || device.rfind("cuda:", 0) == 0) {
    if (!torch::cuda::is_available()) {
      usage_error("device '{}' requested but CUDA is not available (this LibTorch build has no CUDA, or no GPU is "
                  "visible); use --device cpu",
                  device);
    }
    try {
      const c10::Device d(device);
      if (d.has_index() && d.index() >= static_cast<int>(torch::cuda::device_count())) {
        usage_error("device '{}' requested but only {} CUDA device(s) are visible", device, torch::cuda::device_count());
      }
      return d;
    } catch (const c10::Error&) {
      usage_error("device '{}' is malformed (expected cpu, cuda or cuda:N)", device);
    }
  }
  usage_error("device '{}' is not allowed: expected cpu, cuda or cuda:N", device);
}

void check_device(const std::string& device) { (void)resolve_device(device); }

void apply_torch_runtime(const TorchRuntimeSettings& settings) {
  check_device(settings.device);
  if (settings.threads < 1) usage_error("runtime setting 'threads' = {} is not allowed: expected >= 1", settings.threads);
  torch::set_num_threads(settings.threads);
}

int torch_thread_count() { return torch::get_num_threads(); }

}  // namespace skipframe
