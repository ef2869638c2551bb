#include "agents/nn/module_state.h"

#include <torch/torch.h>

#include <fmt/format.h>

#include <cstring>

namespace skipframe {

void ModuleStateWriter::module(const std::string& key, torch::nn::Module& module) {
  torch::serialize::OutputArchive sub;
  module.save(sub);
  archive_.write(key, sub);
}

void ModuleStateWriter::optimizer(const std::string& key, torch::optim::Optimizer& optimizer) {
  torch::serialize::OutputArchive sub;
  optimizer.save(sub);
  archive_.write(key, sub);
}

void ModuleStateWriter::tensor(const std::string& key, torch::Tensor& tensor) { archive_.write(key, tensor.detach()); }

void ModuleStateWriter::generator(const std::string& key, at::Generator& generator) {
  archive_.write(key, generator.get_state());
}

void ModuleStateWriter::integers(const std::string& key, const std::vector<std::int64_t*>& values) {
  std::vector<std::int64_t> copy;
  for (const std::int64_t* value : values) copy.push_back(*value);
  archive_.write(key, torch::tensor(copy, torch::kInt64));
}

void ModuleStateWriter::text(const std::string& key, const std::function<std::string()>& get,
                             const std::function<void(const std::string&)>&) {
  const std::string bytes = get();
  torch::Tensor t = torch::empty({static_cast<std::int64_t>(bytes.size())}, torch::kUInt8);
  if (!bytes.empty()) std::memcpy(t.data_ptr<std::uint8_t>(), bytes.data(), bytes.size());
  archive_.write(key, t);
}

void ModuleStateReader::module(const std::string& key, torch::nn::Module& module) {
  torch::serialize::InputArchive sub;
  archive_.read(key, sub);
  module.load(sub);
}

void ModuleStateReader::optimizer(const std::string& key, torch::optim::Optimizer& optimizer) {
  torch::serialize::InputArchive sub;
  archive_.read(key, sub);
  optimizer.load(sub);
}

void ModuleStateReader::tensor(const std::string& key, torch::Tensor& tensor) {
  torch::Tensor saved;
  archive_.read(key, saved);
  torch::NoGradGuard no_grad;
  tensor.copy_(saved);
}

void ModuleStateReader::generator(const std::string& key, at::Generator& generator) {
  torch::Tensor state;
  archive_.read(key, state);
  generator.set_state(state.to(torch::kCPU));
}

void ModuleStateReader::integers(const std::string& key, const std::vector<std::int64_t*>& values) {
  torch::Tensor saved;
  archive_.read(key, saved);
  saved = saved.to(torch::kCPU).contiguous();
  if (saved.numel() != static_cast<std::int64_t>(values.size())) {
    TORCH_CHECK(false, fmt::format("'{}' holds {} integers, expected {}", key, saved.numel(), values.size()));
  }
  for (std::size_t i = 0; i < values.size(); ++i) *values[i] = saved[static_cast<std::int64_t>(i)].item<std::int64_t>();
}

void ModuleStateReader::text(const std::string& key, const std::function<std::string()>&,
                             const std::function<void(const std::string&)>& set) {
  torch::Tensor saved;
  archive_.read(key, saved);
  const torch::Tensor c = saved.contiguous().to(torch::kCPU);
  set(std::string(reinterpret_cast<const char*>(c.data_ptr<std::uint8_t>()), static_cast<std::size_t>(c.numel())));
}

}  // namespace skipframe
