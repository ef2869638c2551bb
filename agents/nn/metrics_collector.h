#pragma once
// MetricsCollector: scalar diagnostics of one update, kept as device tensors and copied to the
// host once at the end (one sync per update, and none on updates that collect nothing).
#include <torch/types.h>

#include <string>
#include <utility>
#include <vector>

#include "agents/api/agent.h"

namespace skipframe {

class MetricsCollector {
 public:
  explicit MetricsCollector(bool active) : active_(active) {}
  bool active() const { return active_; }

  void add(const std::string& name, const torch::Tensor& scalar) {
    if (active_) tensors_.emplace_back(name, scalar.detach().reshape({}).to(torch::kDouble));
  }
  void add(const std::string& name, double value) {
    if (active_) values_[name] = value;
  }

  Metrics finish() {
    Metrics out = values_;
    if (!tensors_.empty()) {
      std::vector<torch::Tensor> list;
      for (const auto& entry : tensors_) list.push_back(entry.second);
      const torch::Tensor host = torch::stack(list).to(torch::kCPU);
      const double* data = host.data_ptr<double>();
      for (std::size_t i = 0; i < tensors_.size(); ++i) out[tensors_[i].first] = data[i];
    }
    return out;
  }

 private:
  bool active_;
  std::vector<std::pair<std::string, torch::Tensor>> tensors_;
  Metrics values_;
};

}  // namespace skipframe
